find_package(GTest REQUIRED)
include(GoogleTest)

# Debian's python3 has numpy (the python3 on PATH may not): the deck-driving test scripts use it.
find_program(IBD_NUMPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT IBD_NUMPY_PYTHON)
  find_program(IBD_NUMPY_PYTHON NAMES python3)
endif()

add_subdirectory(support)

# What the deck tests of every area share: the decks and the --exe argument of their runners.
set(decks ${PROJECT_SOURCE_DIR}/liggghts_inputs)
set(exe --exe $<TARGET_FILE:liggghts-ibd>)

# Each area keeps its tests in its own folder; labels: core, integrators, liggghts, opencl, sqhost, contacts.
# liggghts and contacts test the LIGGGHTS adapter: none of theirs without it (-DIBD_WITH_LIGGGHTS=OFF).
foreach(area core integrators opencl liggghts sqhost contacts)
  if(area MATCHES "^(liggghts|contacts)$" AND NOT TARGET ibd_liggghts_args)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
