find_package(GTest REQUIRED)
include(GoogleTest)

# Debian's python3 has numpy (the python3 on PATH may not): the deck-driving test scripts use it.
find_program(IBD_NUMPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT IBD_NUMPY_PYTHON)
  find_program(IBD_NUMPY_PYTHON NAMES python3)
endif()

add_subdirectory(support)

# Each area keeps its tests in its own folder; labels: core, integrators, liggghts, opencl, sqhost, contacts.
foreach(area core integrators opencl liggghts sqhost contacts)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
