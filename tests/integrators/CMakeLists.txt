# Integrator tests (label: integrators). Each executable is one ctest group via gtest discovery.
foreach(t test_schemes test_order test_extremes)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ibd_core ibd_test_support GTest::gtest_main)
  gtest_discover_tests(${t} PROPERTIES LABELS integrators DISCOVERY_TIMEOUT 60)
endforeach()

# ibd-stiffness smoke test: one row of the stiffness table in CSV.
add_test(NAME ibd_stiffness_smoke
         COMMAND ibd-stiffness --grids 8 --m 2 --axes 1:1:1 --power-max 8 --iterations 2000 --csv)
set_tests_properties(ibd_stiffness_smoke PROPERTIES LABELS integrators
                     PASS_REGULAR_EXPRESSION "8,2,1:1:1,0\\.0[0-9]+,0\\.0[0-9]+,")

# post/error_vs_time.py --quick: every scheme through ibd-solo --json, CSV + PNG written.
if(EXISTS /usr/bin/python3)
  add_test(NAME error_vs_time_quick
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/post/error_vs_time.py --quick
                   --solo $<TARGET_FILE:ibd-solo> --out ${CMAKE_CURRENT_BINARY_DIR}/error_vs_time)
  set_tests_properties(error_vs_time_quick PROPERTIES LABELS integrators TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "wrote .*error_vs_time_quick.csv")
  # Particle mode on the unit sphere, whose series solution is known (docs/accuracy.md): the
  # Richardson reference holds the series centre value within its uncertainty, the observed
  # spatial orders lie in [1.6, 2.4], and the recommended setting, re-run, meets --tol against the
  # reference and (centre) against the series. Exit status 1 when any of these fails.
  add_test(NAME error_vs_time_sphere_check
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/post/error_vs_time.py
                   --shape 1,1,1,2 --init 1 --bc all:dirichlet:0 --t-end 0.1
                   --grids 4,6,8 --ref-grids 8,12,16 --tol 0.05 --check --expect-order 1.6,2.4
                   --solo $<TARGET_FILE:ibd-solo> --out ${CMAKE_CURRENT_BINARY_DIR}/error_vs_time
                   --name sphere_check)
  set_tests_properties(error_vs_time_sphere_check PROPERTIES LABELS integrators TIMEOUT 120)
  # Bad input is judged by ibd-solo itself and reported in its form, naming the argument.
  add_test(NAME error_vs_time_bad_bc
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/post/error_vs_time.py
                   --shape 1,1,1,2 --bc all:foo:1 --t-end 1 --solo $<TARGET_FILE:ibd-solo>)
  set_tests_properties(error_vs_time_bad_bc PROPERTIES LABELS integrators TIMEOUT 30
                       PASS_REGULAR_EXPRESSION "ERROR: argument --bc unknown condition 'foo'")
endif()
