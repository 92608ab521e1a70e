find_package(GTest REQUIRED)
include(GoogleTest)

# Each area keeps its tests in its own folder; labels: core, integrators, liggghts, opencl, sqhost, contacts.
foreach(area core integrators opencl liggghts sqhost contacts)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
