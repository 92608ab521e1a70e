# Smoke tests of liggghts-ibd-sq on the superquadric LIGGGHTS host (label sqhost): two superquadrics
# collide (atom_style superquadric), fix ibd/superquadric holds one surface hot; serial and on two
# ranks (one particle per rank). Only when the target exists (-DIBD_WITH_SQ_HOST=ON and
# hosts/liggghts-sq/build.sh has installed the host).
if(NOT TARGET liggghts-ibd-sq)
  return()
endif()
find_package(MPI COMPONENTS CXX)
find_program(IBD_SQ_PYTHON NAMES python3)
set(run ${IBD_SQ_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sq.py --exe $<TARGET_FILE:liggghts-ibd-sq>
        --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.sq_collision)
add_test(NAME sqhost.collision_smoke COMMAND ${run} --work ${CMAKE_CURRENT_BINARY_DIR}/work/collision)
set_tests_properties(sqhost.collision_smoke PROPERTIES LABELS sqhost TIMEOUT 120)
if(MPIEXEC_EXECUTABLE)
  add_test(NAME sqhost.collision_np2
           COMMAND ${run} --work ${CMAKE_CURRENT_BINARY_DIR}/work/collision_np2 --np 2
                   --mpiexec ${MPIEXEC_EXECUTABLE})
  set_tests_properties(sqhost.collision_np2 PROPERTIES LABELS sqhost TIMEOUT 120)
endif()
