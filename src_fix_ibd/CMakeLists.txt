# Core: numerics only, no LIGGGHTS, OpenCL or MPI.
add_library(ibd_core STATIC
  core/ibd/geometry.cpp
  core/ibd/metric.cpp
  core/ibd/boundary.cpp
  core/ibd/operator.cpp
  core/ibd/stepper.cpp
  core/ibd/integrators.cpp
  core/ibd/solver.cpp
  core/ibd/reference.cpp
  core/ibd/json.cpp
  core/ibd/contact.cpp
  core/ibd/fct.cpp
  core/ibd/lumped.cpp
  core/ibd/memory.cpp
  core/ibd/generation.cpp
  core/ibd/anisotropy.cpp
  core/ibd/properties.cpp
  core/ibd/phase_timer.cpp
)
target_include_directories(ibd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core ${IBD_KERNEL_DIR})
target_link_libraries(ibd_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE ibd_warnings)

# I/O: VTK XML writer for internal fields.
if(IBD_WITH_VTK)
  find_package(VTK 9 COMPONENTS IOXML CommonDataModel CommonCore QUIET)
  if(NOT VTK_FOUND)
    message(WARNING "VTK 9 not found: building without the VTK writer")
    set(IBD_WITH_VTK OFF PARENT_SCOPE)
    set(IBD_WITH_VTK OFF)
  endif()
endif()
add_library(ibd_io STATIC io/vtk_writer.cpp io/slice.cpp)
target_include_directories(ibd_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibd_io PUBLIC ibd_core PRIVATE ibd_warnings)
if(IBD_WITH_VTK)
  target_compile_definitions(ibd_io PUBLIC IBD_HAVE_VTK=1)
  target_link_libraries(ibd_io PRIVATE VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
endif()

# Per-step error estimate of the fix's error_estimate keyword (docs/accuracy.md).
target_sources(ibd_core PRIVATE core/ibd/error_estimate.cpp)

# Fused CPU sweep (docs/perf.md).
target_sources(ibd_core PRIVATE core/ibd/sweep.cpp)
# Its vector clones must round as the scalar kernel does: no FMA contraction.
set_source_files_properties(core/ibd/sweep.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Extra core sources (integrators and tools) -- keep additions inside this block.
# BEGIN integrators block
target_sources(ibd_core PRIVATE core/ibd/rkl2.cpp core/ibd/implicit.cpp)
add_executable(ibd-stiffness apps/ibd_stiffness.cpp apps/cli.cpp)
target_include_directories(ibd-stiffness PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibd-stiffness PRIVATE ibd_core ibd_warnings)
# END integrators block

add_executable(ibd-solo apps/ibd_solo.cpp apps/cli.cpp)
target_include_directories(ibd-solo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibd-solo PRIVATE ibd_core ibd_io ibd_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/opencl/CMakeLists.txt AND IBD_WITH_OPENCL)
  add_subdirectory(opencl)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/ibd_bench.cpp)
  add_executable(ibd-bench apps/ibd_bench.cpp apps/cli.cpp)
  target_include_directories(ibd-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(ibd-bench PRIVATE ibd_core ibd_io ibd_warnings)
  if(TARGET ibd_opencl)
    target_link_libraries(ibd-bench PRIVATE ibd_opencl)
  endif()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts/CMakeLists.txt AND IBD_WITH_LIGGGHTS)
  add_subdirectory(liggghts)
endif()
# liggghts-ibd-sq: the same adapter against a superquadric-enabled LIGGGHTS built from Debian's
# source package (hosts/liggghts-sq/); off unless that host has been built.
option(IBD_WITH_SQ_HOST "Build liggghts-ibd-sq against the superquadric LIGGGHTS host" OFF)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liggghts_sq/CMakeLists.txt AND IBD_WITH_SQ_HOST)
  add_subdirectory(liggghts_sq)
endif()

foreach(tool ibd-solo ibd-bench ibd-stiffness)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION bin)
  endif()
endforeach()
# For other LIGGGHTS drivers: link these archives (and libliggghts, MPI, VTK, OpenMP) and call
# ibd::lig::ibd_register_styles(lmp) from liggghts/ibd_liggghts.hpp before reading the input.
if(TARGET ibd_liggghts)
  install(TARGETS ibd_liggghts ibd_liggghts_args ibd_io ibd_core ARCHIVE DESTINATION lib)
  install(FILES liggghts/ibd_liggghts.hpp DESTINATION include/liggghts-ibd/liggghts)
endif()

# BEGIN pool block
# Multi-particle pool and the OpenMP CPU engine (core; used by ibd-bench, the OpenCL engine
# and the LIGGGHTS adapter).
target_sources(ibd_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/ibd/pool.cpp)
# END pool block
