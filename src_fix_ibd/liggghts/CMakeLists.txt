# LIGGGHTS adapter: fix ibd/superquadric (library ibd_liggghts) and the liggghts-ibd driver,
# linked against Debian's libliggghts (headers in /usr/include/liggghts).
find_package(MPI REQUIRED COMPONENTS CXX)
find_library(LIGGGHTS_LIBRARY NAMES liggghts)
find_path(LIGGGHTS_INCLUDE_DIR NAMES lammps.h PATH_SUFFIXES liggghts)
if(NOT LIGGGHTS_LIBRARY OR NOT LIGGGHTS_INCLUDE_DIR)
  message(FATAL_ERROR "libliggghts not found (apt-get install libliggghts-dev), "
                      "or configure with -DIBD_WITH_LIGGGHTS=OFF")
endif()
message(STATUS "LIGGGHTS: ${LIGGGHTS_LIBRARY} (${LIGGGHTS_INCLUDE_DIR})")

# The argument parser and the per-atom restart record have no LIGGGHTS dependency (unit-tested
# and fuzzed on their own).
add_library(ibd_liggghts_args STATIC fix_args.cpp restart_record.cpp contact_exchange.cpp)
target_include_directories(ibd_liggghts_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ibd_liggghts_args PUBLIC ibd_core PRIVATE ibd_warnings)

add_library(ibd_liggghts STATIC fix_ibd_superquadric.cpp fix_ibd_area_correction.cpp thermal_walls.cpp fix_ibd_properties.cpp
            sq_bodies.cpp thermal_bodies.cpp region_boundaries.cpp vtk_series.cpp fix_ibd_error_estimate.cpp sq_atoms.cpp register.cpp fix_ibd_timing.cpp)
target_include_directories(ibd_liggghts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(ibd_liggghts SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
# Generated style_*.h headers that fix_wall_gran.h includes but the Debian package lacks.
target_include_directories(ibd_liggghts PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/stubs)
target_link_libraries(ibd_liggghts PUBLIC ibd_liggghts_args ibd_core ibd_io ${LIGGGHTS_LIBRARY}
                      MPI::MPI_CXX ${CMAKE_DL_LIBS} PRIVATE ibd_warnings)

if(TARGET ibd_opencl)  # backend opencl of the fix
  target_link_libraries(ibd_liggghts PUBLIC ibd_opencl)
  target_compile_definitions(ibd_liggghts PRIVATE IBD_HAVE_OPENCL=1)
endif()

add_executable(liggghts-ibd main.cpp)
target_link_libraries(liggghts-ibd PRIVATE ibd_liggghts ibd_warnings)
install(TARGETS liggghts-ibd RUNTIME DESTINATION bin)
