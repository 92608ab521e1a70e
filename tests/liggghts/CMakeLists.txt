# Tests of the LIGGGHTS adapter (label: liggghts). Decks in liggghts_inputs/ and bad_inputs/,
# driven by run_case.py (Debian's /usr/bin/python3 with numpy), compared by dumpcompare.py.
ibd_gtest(test_fix_args liggghts ibd_liggghts_args GTest::gtest_main)
ibd_gtest(test_adapter_modules liggghts ibd_liggghts_args ibd_test_support GTest::gtest_main)

if(NOT TARGET liggghts-ibd)
  return()
endif()
ibd_gtest(test_embedded liggghts ibd_liggghts ibd_test_mpi_main)
ibd_gtest(test_embedded_estimate liggghts ibd_liggghts ibd_test_mpi_main)
ibd_gtest(test_thermal_bodies liggghts ibd_liggghts ibd_test_mpi_main)

set(run ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ref ${CMAKE_CURRENT_SOURCE_DIR}/reference)
# liggghts.NAME: run_case.py CASE on DECK in work/FOLDER with the further arguments (label
# liggghts, 120 s).
function(run_case_test name case deck folder)
  add_test(NAME liggghts.${name} COMMAND ${run} ${case} ${exe} --deck ${deck} --work ${work}/${folder} ${ARGN})
  set_tests_properties(liggghts.${name} PROPERTIES LABELS liggghts TIMEOUT 120)
endfunction()

add_test(NAME liggghts.single_vs_ibd_solo
         COMMAND ${run} solo ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_particle
                 --work ${work}/single)
add_test(NAME liggghts.ballistic_np124
         COMMAND ${run} ranks ${exe} --deck ${decks}/in.ballistic --data ${decks}/data.ballistic
                 --work ${work}/ballistic --np 1 2 4 --ref ${ref}/ballistic.dump)
# np 1 is also checked against the committed reference dump (insertion depends on the rank count).
add_test(NAME liggghts.poured_ledger_np1
         COMMAND ${run} ledger ${exe} --deck ${decks}/in.poured_bed --work ${work}/poured_np1
                 --np 1 --tol 1e-10 --dump poured.dump --ref ${ref}/poured.dump)
foreach(np 2 4)
  add_test(NAME liggghts.poured_ledger_np${np}
           COMMAND ${run} ledger ${exe} --deck ${decks}/in.poured_bed --work ${work}/poured_np${np}
                   --np ${np} --tol 1e-10)
endforeach()
add_test(NAME liggghts.restart_bitwise
         COMMAND ${run} restart ${exe} --deck ${decks}/in.restart --data ${decks}/data.ballistic
                 --work ${work}/restart)
add_test(NAME liggghts.restart_static_bed
         COMMAND ${run} restart ${exe} --deck ${decks}/in.restart --data ${decks}/data.static_bed
                 --work ${work}/restart_static)
add_test(NAME liggghts.restart_np2_then_np1
         COMMAND ${run} restart ${exe} --deck ${decks}/in.restart --data ${decks}/data.ballistic
                 --work ${work}/restart_np2 --np 2)
add_test(NAME liggghts.vtk_series
         COMMAND ${run} vtk ${exe} --deck ${decks}/in.vtk_fields --data ${decks}/data.ballistic
                 --work ${work}/vtk --np 2)
add_test(NAME liggghts.float_precision
         COMMAND ${run} float ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_particle --work ${work}/float)
add_test(NAME liggghts.economy
         COMMAND ${run} economy ${exe} --deck ${decks}/in.quiescent_bed --work ${work}/economy)

file(GLOB bad_decks ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.in)
foreach(deck ${bad_decks})
  get_filename_component(name ${deck} NAME_WE)
  add_test(NAME liggghts.bad.${name}
           COMMAND ${run} bad ${exe} --deck ${deck} --work ${work}/bad
                   --common ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/common)
  list(APPEND bad_tests liggghts.bad.${name})
endforeach()

set_tests_properties(liggghts.single_vs_ibd_solo liggghts.ballistic_np124 liggghts.poured_ledger_np1
                     liggghts.poured_ledger_np2 liggghts.poured_ledger_np4 liggghts.restart_bitwise liggghts.restart_static_bed liggghts.restart_np2_then_np1
                     liggghts.vtk_series liggghts.float_precision liggghts.economy ${bad_tests}
                     PROPERTIES LABELS liggghts TIMEOUT 120)
# Each test has its own work folder (the bad decks share one, with logs named by deck), so
# ctest -j is safe. np > 1 runs `mpirun` from PATH (--allow-run-as-root as root, --oversubscribe).

run_case_test(convection_property_atom_vs_ibd_solo solo ${decks}/in.single_convection convection
              --solo $<TARGET_FILE:ibd-solo>)

# Two blockiness exponents (n1 != n2) on the sphere host: a wall-heated chain of two shape types;
# the ledger closes (|f_heat[6]| <= 1e-10) while the walls change the stored heat.
run_case_test(two_exponents_ledger ledger ${decks}/in.two_exponents two_exponents --np 1 --tol 1e-10 --static)

add_test(NAME liggghts.dumpcompare_tool COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_dumpcompare.py)
set_tests_properties(liggghts.dumpcompare_tool PROPERTIES LABELS liggghts)

# surface_temperature REGION T: on while the particle centre is inside the region, off outside.
run_case_test(region_rule_inside_vs_ibd_solo solo ${decks}/in.single_particle region_inside
              --solo $<TARGET_FILE:ibd-solo> --var where=inside)
run_case_test(region_rule_outside_adiabatic solo ${decks}/in.single_particle region_outside
              --solo $<TARGET_FILE:ibd-solo> --var where=outside --bc none)

# Every scheme of the core table runs through the fix with ibd-solo's numbers.
run_case_test(schemes_vs_ibd_solo schemes ${decks}/in.single_particle schemes --solo $<TARGET_FILE:ibd-solo>)

# `clear` keeps fix ibd/superquadric registered: one deck defines and runs it twice with `clear`
# in between; both passes run and keep the ledger closed (|f_heat[6]| <= 1e-10).
run_case_test(clear_keeps_style ledger ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.clear_keeps_style clear_keeps_style
              --np 1 --tol 1e-10 --static)

# A fix heat/gran deck (f_Temp / f_heatFlux dumps, `set ... Temp` mid-run, `set ... heatSource`)
# with only its thermal fix line replaced: dumped properties equal the fix's columns, the set
# particles become uniform, heatSource raises stored heat by N Q t, the ledger closes.
add_test(NAME liggghts.heatgran_properties
         COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/heatgran_props.py ${exe}
                 --deck ${decks}/in.heatgran_props --work ${work}/heatgran_props)
set_tests_properties(liggghts.heatgran_properties PROPERTIES LABELS liggghts TIMEOUT 180)

# area_correction yes: heat/gran's corrected contact area (three overlaps, 1e-12) and the stiff
# deck's conductance from a softened one (5 %).
add_test(NAME liggghts.area_correction
         COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/area_correction.py ${exe}
                 --deck ${decks}/in.area_correction --work ${work}/area_correction)
set_tests_properties(liggghts.area_correction PROPERTIES LABELS liggghts TIMEOUT 240)

# Fuzz (label fuzz; also in the sanitize subset): 2 x 10^4 generated fix argument lists, 4000
# damaged per-atom restart records plus every single bit flip of one, without LIGGGHTS; then
# damaged and mismatched restart files through liggghts-ibd (each an ERROR naming the atom id).
foreach(t test_fuzz_fix_args test_fuzz_restart)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ibd_liggghts_args ibd_test_support GTest::gtest_main)
  add_test(NAME liggghts.${t} COMMAND ${t})
endforeach()
add_test(NAME liggghts.restart_damage
         COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart_damage.py ${exe}
                 --deck ${decks}/in.restart_damage --work ${work}/restart_damage)
set_tests_properties(liggghts.test_fuzz_fix_args liggghts.test_fuzz_restart liggghts.restart_damage
                     PROPERTIES LABELS "liggghts;fuzz;sanitize" TIMEOUT 120)
# -DIBD_SANITIZE=ON: the rest of the sanitize subset (tests/sanitize). Debian's libliggghts and
# Open MPI are not instrumented: their leak reports are noise (detect_leaks=0); any UBSan finding
# stops the program (halt_on_error, and -fno-sanitize-recover in the build).
if(IBD_SANITIZE)
  # asan.supp: a use-after-free in LIGGGHTS' own error printing (see the file).
  set(sanitize_env "ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1:suppressions=${PROJECT_SOURCE_DIR}/tests/sanitize/asan.supp"
                   "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1" "OMP_NUM_THREADS=1")
  set_tests_properties(liggghts.test_fuzz_fix_args liggghts.test_fuzz_restart liggghts.restart_damage
                       PROPERTIES ENVIRONMENT "${sanitize_env}")
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/sanitize ${CMAKE_CURRENT_BINARY_DIR}/sanitize)
endif()

# The main deck (in.demo_heated_bed) under every heating scheme, grids 8 and 12, shortened
# (settle 8000 steps: the first particles are on the floor; heat 50 / 20 steps): runs to its end
# with the ledger closed to 1e-10. Grids 16 and 24: tests/integrators/run_demo_schemes.py
# (docs/integrators.md).
foreach(grid 8 12)
  if(grid EQUAL 8)
    set(nheat 50)
  else()
    set(nheat 20)
  endif()
  foreach(scheme implicit implicit-be trbdf2 rkl2 auto)
    add_test(NAME liggghts.demo_heated_bed_grid${grid}_${scheme}
             COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/tests/integrators/run_demo_schemes.py
                     --exe $<TARGET_FILE:liggghts-ibd> --work ${work}/demo_schemes --grids ${grid}
                     --schemes ${scheme} --nsettle 8000 --nheat ${nheat})
    set_tests_properties(liggghts.demo_heated_bed_grid${grid}_${scheme} PROPERTIES LABELS liggghts
                         TIMEOUT 120)
  endforeach()
endforeach()
# Grid 16, the packing of the full settling run (its DEM only: --settle-without-fix), 60 heating
# steps: Crank-Nicolson diverged here at the 39th thermal step before the exchange bound took its
# response into account (docs/contacts.md, "Explicit coupling and the scheme"); rkl2 (67 s) is
# left to the full run (docs/hardening.md).
foreach(scheme implicit implicit-be trbdf2 auto)
  add_test(NAME liggghts.demo_heated_bed_grid16_${scheme}
           COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/tests/integrators/run_demo_schemes.py
                   --exe $<TARGET_FILE:liggghts-ibd> --work ${work}/demo_schemes16 --grids 16
                   --schemes ${scheme} --nheat 60 --settle-without-fix --expect-bound)
  set_tests_properties(liggghts.demo_heated_bed_grid16_${scheme} PROPERTIES LABELS liggghts TIMEOUT 180)
endforeach()

# Heat generated inside particles (heat_generation; docs/sources.md): a constant volumetric
# source in an adiabatic bed raises every mean temperature by q t / (rho c_p) (1e-9) and
# f_heat[12] = stored change; with an Arrhenius part the ledger closes to 1e-10 on np 1 and 2 and
# with every scheme on np 1.
run_case_test(generation_bed generation ${decks}/in.generation_bed generation)
# The reactive bed (docs/sources.md): the lumped bed stays hot but safe, the resolved one runs
# away at its centres and stops with the thermal-runaway ERROR of stop_above (atom id, step).
add_test(NAME liggghts.reactive_bed
         COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/post/reactive_bed.py ${exe} --work ${work}/reactive_bed --check)
set_tests_properties(liggghts.reactive_bed PROPERTIES LABELS liggghts TIMEOUT 300)

# conductivity_tensor: one anisotropic particle in LIGGGHTS = ibd-solo --k-tensor (per-atom columns).
run_case_test(conductivity_tensor_vs_ibd_solo solo ${decks}/in.single_tensor single_tensor
              --solo $<TARGET_FILE:ibd-solo>)

# k_table, cp_table: one particle with k(T), c_p(T) in LIGGGHTS = ibd-solo --k-table --cp-table
# (per-atom columns and the stored heat rho V H(T)).
run_case_test(property_tables_vs_ibd_solo solo ${decks}/in.single_tables single_tables
              --solo $<TARGET_FILE:ibd-solo>)

# The fix's timing breakdown (post_run): one table per run, every section, the parts add up to
# the fix total within 5 %, np 1 and np 2 (small poured bed with contacts, convection and VTK).
add_test(NAME liggghts.timing_breakdown
         COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/timing_breakdown.py --exe $<TARGET_FILE:liggghts-ibd>
                 --deck ${decks}/in.poured_bed_2000 --work ${work}/timing_breakdown --np 1 2)
set_tests_properties(liggghts.timing_breakdown PROPERTIES LABELS liggghts TIMEOUT 120)

# error_estimate (docs/accuracy.md): per-atom results bit for bit with and without it, the four
# estimate entries the same bits on np 1 and np 2, the end-of-run log line.
add_test(NAME liggghts.error_estimate_np12
         COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/error_estimate.py $<TARGET_FILE:liggghts-ibd>
                 --deck ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.error_estimate --data ${decks}/data.ballistic
                 --work ${work}/error_estimate)
set_tests_properties(liggghts.error_estimate_np12 PROPERTIES LABELS liggghts TIMEOUT 120)
