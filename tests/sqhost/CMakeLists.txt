# Smoke tests of liggghts-ibd-sq on the superquadric LIGGGHTS host (label sqhost): two superquadrics
# collide (atom_style superquadric), fix ibd/superquadric holds one surface hot; serial and on two
# ranks (one particle per rank). Only when the target exists (-DIBD_WITH_SQ_HOST=ON and
# hosts/liggghts-sq/build.sh has installed the host).
if(NOT TARGET liggghts-ibd-sq)
  return()
endif()
find_package(MPI COMPONENTS CXX)
set(run ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sq.py --exe $<TARGET_FILE:liggghts-ibd-sq>
        --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.sq_collision)
add_test(NAME sqhost.collision_smoke COMMAND ${run} --work ${CMAKE_CURRENT_BINARY_DIR}/work/collision)
set_tests_properties(sqhost.collision_smoke PROPERTIES LABELS sqhost TIMEOUT 120)
if(MPIEXEC_EXECUTABLE)
  add_test(NAME sqhost.collision_np2
           COMMAND ${run} --work ${CMAKE_CURRENT_BINARY_DIR}/work/collision_np2 --np 2
                   --mpiexec ${MPIEXEC_EXECUTABLE})
  set_tests_properties(sqhost.collision_np2 PROPERTIES LABELS sqhost TIMEOUT 120)
endif()
# The collision with contact heat: the adiabatic particle takes heat where the superquadrics touch.
add_test(NAME sqhost.collision_contact_heat
         COMMAND ${run} --work ${CMAKE_CURRENT_BINARY_DIR}/work/collision_contact --model slab_pointsource)
set_tests_properties(sqhost.collision_contact_heat PROPERTIES LABELS sqhost TIMEOUT 120)

# Contact point of two superquadrics at rest: on both surfaces and as the pair style's (gtest,
# embedded LIGGGHTS on the superquadric host).
add_executable(test_sq_contact test_sq_contact.cpp)
target_link_libraries(test_sq_contact PRIVATE ibd_liggghts_sq ibd_test_mpi_main)
set_target_properties(test_sq_contact PROPERTIES BUILD_RPATH ${IBD_SQ_PREFIX}/lib)
gtest_discover_tests(test_sq_contact PROPERTIES LABELS sqhost DISCOVERY_TIMEOUT 60)

# Static bed of 27 mixed superquadrics (in.sq_static_bed, random orientations), closed and
# adiabatic: stored heat constant to 1e-10, temperatures move by > 1 K, np 2 equals np 1 per atom
# to 1e-12 (tests/contacts/run_contacts.py ranks, reused).
set(sq_run_contacts ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/tests/contacts/run_contacts.py)
set(sq_exe --exe $<TARGET_FILE:liggghts-ibd-sq>)
set(sq_decks ${PROJECT_SOURCE_DIR}/liggghts_inputs)
add_test(NAME sqhost.static_bed_np12
         COMMAND ${sq_run_contacts} ranks ${sq_exe} --deck ${sq_decks}/in.sq_static_bed
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/static_bed --np 1 2 --dump sq_static_bed.dump --tol 1e-12)
set_tests_properties(sqhost.static_bed_np12 PROPERTIES LABELS sqhost TIMEOUT 120)

# The mixed bed (in.sq_mixed_bed, 12 particles: blocky m = 7, elongated 3:1:1, near-spheres m = 2.2)
# poured hot/cold into adiabatic walls: stored heat constant to 1e-10 while contacts open, close
# and move; and heated from the floor on both hosts (the Debian twin in.sq_mixed_bed_spheres):
# heat flows in, ledger closed, VTK of shapes and fields, the comparison plot is made.
set(sq_run_beds ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sq_beds.py)
add_test(NAME sqhost.mixed_bed_energy
         COMMAND ${sq_run_beds} energy ${sq_exe} --deck ${sq_decks}/in.sq_mixed_bed
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/mixed_energy)
set_tests_properties(sqhost.mixed_bed_energy PROPERTIES LABELS sqhost TIMEOUT 120)
# The same on 2 ranks (split along z: particles migrate while they fall, with their fields).
add_test(NAME sqhost.mixed_bed_energy_np2
         COMMAND ${sq_run_beds} energy ${sq_exe} --deck ${sq_decks}/in.sq_mixed_bed --np 2
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/mixed_energy_np2)
set_tests_properties(sqhost.mixed_bed_energy_np2 PROPERTIES LABELS sqhost TIMEOUT 120)
if(TARGET liggghts-ibd)
  add_test(NAME sqhost.mixed_bed_both_hosts
           COMMAND ${sq_run_beds} twin ${sq_exe} --exe-sphere $<TARGET_FILE:liggghts-ibd>
                   --deck ${sq_decks}/in.sq_mixed_bed --deck-sphere ${sq_decks}/in.sq_mixed_bed_spheres
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/mixed_twin)
  set_tests_properties(sqhost.mixed_bed_both_hosts PROPERTIES LABELS sqhost TIMEOUT 120)
endif()

# Input errors on the superquadric host (tests/liggghts/run_case.py bad; setup bad_inputs/base.sq).
file(GLOB sq_bad_decks ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.in)
foreach(deck ${sq_bad_decks})
  get_filename_component(name ${deck} NAME_WE)
  add_test(NAME sqhost.bad.${name}
           COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/tests/liggghts/run_case.py bad ${sq_exe} --deck ${deck}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/bad --common ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/base.sq)
  set_tests_properties(sqhost.bad.${name} PROPERTIES LABELS sqhost TIMEOUT 60)
endforeach()

# Restart on the superquadric host (in.sq_restart: 8 superquadrics, contacts open): run N on
# np 2 + write_restart + read_restart on np 1 + run N equals run 2N bit for bit.
add_test(NAME sqhost.restart_bitwise
         COMMAND ${sq_run_contacts} restart ${sq_exe} --deck ${sq_decks}/in.sq_restart
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/restart --np 2)
set_tests_properties(sqhost.restart_bitwise PROPERTIES LABELS sqhost TIMEOUT 120)
