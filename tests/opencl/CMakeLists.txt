# The OpenCL engine (when built) against the CPU pool engine (tests/core/test_pool.cpp). Label: opencl.

if(TARGET ibd_opencl)
  add_executable(test_opencl_engine test_engine.cpp)
  target_link_libraries(test_opencl_engine PRIVATE ibd_opencl ibd_test_support GTest::gtest_main)
  # pocl compiles each program (precision, grid, work-group size, scheme) on its first use and
  # keeps it in its cache: 10-40 s per program on a fresh machine, hence the generous limits.
  gtest_discover_tests(test_opencl_engine PROPERTIES LABELS opencl TIMEOUT 300
                       DISCOVERY_TIMEOUT 30)
endif()

# The fix with backend opencl against backend cpu, one case a deck;dump;scheme;ranks: the poured
# bed under euler (the deck's scheme, left out of the test name), rkl2, euler-fct and auto (all
# run on the engine: the same per-atom columns as backend cpu); in.discharge (contacts,
# insertions and lost atoms) under rkl2 and auto (whose trbdf2 / implicit-be particles the fix
# advances on the host).
# Resident between thermal steps: on the poured bed the traffic line stays at most 1.2 x the
# fields advanced (2.08 when every field went up and down; measured 1.08-1.11).
if(TARGET ibd_opencl AND TARGET liggghts-ibd)
  foreach(case "in.poured_bed;poured.dump;euler;1" "in.poured_bed;poured.dump;euler;2"
               "in.poured_bed;poured.dump;rkl2;1" "in.poured_bed;poured.dump;rkl2;2"
               "in.poured_bed;poured.dump;euler-fct;1" "in.poured_bed;poured.dump;auto;1"
               "in.discharge;discharge.dump;rkl2;1" "in.discharge;discharge.dump;rkl2;2"
               "in.discharge;discharge.dump;auto;1" "in.discharge;discharge.dump;auto;2")
    list(GET case 0 deck)
    list(GET case 1 dump)
    list(GET case 2 scheme)
    list(GET case 3 np)
    get_filename_component(bed ${dump} NAME_WE)
    set(traffic "")
    if(bed STREQUAL "poured")  # fields stay on the device: statistics, tables, insertions
      set(traffic --traffic-max 0.06)
    else()  # and the contact patches' probe cells of the particles in contact
      set(traffic --traffic-max 0.2)
    endif()
    if(scheme STREQUAL "euler")
      set(name opencl.fix_backend_${bed}_np${np})
    else()
      set(name opencl.fix_backend_${bed}_${scheme}_np${np})
    endif()
    add_test(NAME ${name}
             COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fix_backend.py
                     --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/${deck}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/${name} --np ${np} --scheme ${scheme} --dump ${dump} ${traffic})
    set_tests_properties(${name} PROPERTIES LABELS opencl TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
  # The same with a separate device buffer (the path of a discrete device; on pocl zero copy
  # would hide a slot that was written on the host but not uploaded): insertions, deletions, lost
  # atoms and a restart read into the pools must all reach the device. With poison the host
  # copies of the fields the device holds are NaN until fetched: a read that did not fetch would
  # put NaN into the poured bed's columns.
  add_test(NAME opencl.fix_backend_poured_np2_poison
           COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fix_backend.py
                   --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.poured_bed
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fix_backend_poured_poison --np 2 --dump poured.dump
                   --bopts "backend_option poison yes" --traffic-max 0.06)
  set_tests_properties(opencl.fix_backend_poured_np2_poison PROPERTIES LABELS opencl TIMEOUT 300 SKIP_RETURN_CODE 77)
  add_test(NAME opencl.fix_backend_discharge_rkl2_np1_device_copy
           COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fix_backend.py
                   --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.discharge
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fix_backend_discharge_device_copy --np 1
                   --scheme rkl2 --dump discharge.dump --traffic-max 0.2)
  add_test(NAME opencl.fix_backend_restart_device_copy
           COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fix_backend.py
                   --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.contact_restart
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fix_backend_restart_device_copy --restart --tol 1e-12)
  set_tests_properties(opencl.fix_backend_discharge_rkl2_np1_device_copy opencl.fix_backend_restart_device_copy
                       PROPERTIES LABELS opencl TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT IBD_OPENCL_ZERO_COPY=no)
  # A restart written with one backend and read with the other continues to the same values.
  add_test(NAME opencl.fix_backend_restart
           COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fix_backend.py
                   --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.contact_restart
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fix_backend_restart --restart --tol 1e-12)
  set_tests_properties(opencl.fix_backend_restart PROPERTIES LABELS opencl TIMEOUT 300 SKIP_RETURN_CODE 77)
  # One particle store: f_heat[10] of in.scaling (27 particles, grid 32, float) within 1.05 x
  # the field on backend cpu and opencl (the field lives once, in the fix's pool slot).
  add_test(NAME opencl.fix_resident_bytes
           COMMAND ${IBD_NUMPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/resident_bytes.py
                   --exe $<TARGET_FILE:liggghts-ibd> --deck ${PROJECT_SOURCE_DIR}/liggghts_inputs/in.scaling
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fix_resident_bytes)
  set_tests_properties(opencl.fix_resident_bytes PROPERTIES LABELS "opencl;liggghts" TIMEOUT 120)
endif()
