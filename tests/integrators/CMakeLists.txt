# Integrator tests (label: integrators). Each executable is one ctest group via gtest discovery.
foreach(t test_schemes)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ibd_core GTest::gtest_main)
  gtest_discover_tests(${t} PROPERTIES LABELS integrators DISCOVERY_TIMEOUT 60)
endforeach()
