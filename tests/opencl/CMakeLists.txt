# Pool + CPU engine (always) and the OpenCL engine (when built). Label: opencl.
add_executable(test_opencl_pool test_pool.cpp)
target_include_directories(test_opencl_pool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_opencl_pool PRIVATE ibd_core GTest::gtest_main)
gtest_discover_tests(test_opencl_pool PROPERTIES LABELS opencl TIMEOUT 60)

if(TARGET ibd_opencl)
  add_executable(test_opencl_engine test_engine.cpp)
  target_include_directories(test_opencl_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_opencl_engine PRIVATE ibd_opencl GTest::gtest_main)
  gtest_discover_tests(test_opencl_engine PROPERTIES LABELS opencl TIMEOUT 60
                       DISCOVERY_TIMEOUT 30)
endif()
