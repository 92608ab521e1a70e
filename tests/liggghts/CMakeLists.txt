# Tests of the LIGGGHTS adapter (label: liggghts). Decks in liggghts_inputs/ and bad_inputs/,
# driven by run_case.py (Debian's /usr/bin/python3 with numpy), compared by dumpcompare.py.
if(NOT TARGET ibd_liggghts_args)  # configured with -DIBD_WITH_LIGGGHTS=OFF
  return()
endif()
add_executable(test_fix_args test_fix_args.cpp)
target_link_libraries(test_fix_args PRIVATE ibd_liggghts_args GTest::gtest_main)
gtest_discover_tests(test_fix_args PROPERTIES LABELS liggghts DISCOVERY_TIMEOUT 60)

if(NOT TARGET liggghts-ibd)
  return()
endif()
add_executable(test_embedded test_embedded.cpp)
target_link_libraries(test_embedded PRIVATE ibd_liggghts GTest::gtest)
gtest_discover_tests(test_embedded PROPERTIES LABELS liggghts DISCOVERY_TIMEOUT 60)

set(run ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py)
set(exe --exe $<TARGET_FILE:liggghts-ibd>)
set(decks ${PROJECT_SOURCE_DIR}/liggghts_inputs)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ref ${CMAKE_CURRENT_SOURCE_DIR}/reference)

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

add_test(NAME liggghts.convection_property_atom_vs_ibd_solo
         COMMAND ${run} solo ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_convection
                 --work ${work}/convection --bc all:robin:500:350)
set_tests_properties(liggghts.convection_property_atom_vs_ibd_solo PROPERTIES LABELS liggghts TIMEOUT 120)

add_test(NAME liggghts.dumpcompare_tool COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_dumpcompare.py)
set_tests_properties(liggghts.dumpcompare_tool PROPERTIES LABELS liggghts)

# surface_temperature REGION T: on while the particle centre is inside the region, off outside.
add_test(NAME liggghts.region_rule_inside_vs_ibd_solo
         COMMAND ${run} solo ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_particle
                 --work ${work}/region_inside --var where=inside)
add_test(NAME liggghts.region_rule_outside_adiabatic
         COMMAND ${run} solo ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_particle
                 --work ${work}/region_outside --var where=outside --bc none)
set_tests_properties(liggghts.region_rule_inside_vs_ibd_solo liggghts.region_rule_outside_adiabatic
                     PROPERTIES LABELS liggghts TIMEOUT 120)

# Every scheme of the core table runs through the fix with ibd-solo's numbers.
add_test(NAME liggghts.schemes_vs_ibd_solo
         COMMAND ${run} schemes ${exe} --solo $<TARGET_FILE:ibd-solo> --deck ${decks}/in.single_particle
                 --work ${work}/schemes)
set_tests_properties(liggghts.schemes_vs_ibd_solo PROPERTIES LABELS liggghts TIMEOUT 120)
