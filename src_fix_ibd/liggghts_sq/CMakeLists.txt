# liggghts-ibd-sq: the adapter sources of ../liggghts (fix ibd/superquadric, registration, driver),
# compiled against the superquadric-enabled LIGGGHTS host that hosts/liggghts-sq/build.sh installs
# into IBD_SQ_PREFIX (include/liggghts-sq, lib/libliggghts_sq.so, share/liggghts-sq/defines.txt).
# Separate target names (ibd_liggghts_sq, liggghts-ibd-sq): nothing here sees Debian's
# /usr/include/liggghts, and the Debian-host targets of ../liggghts do not see these headers.
set(IBD_SQ_PREFIX "${PROJECT_SOURCE_DIR}/build-sqhost/prefix" CACHE PATH
    "Install prefix of the superquadric LIGGGHTS host (hosts/liggghts-sq/build.sh --prefix)")

set(_sq_inc ${IBD_SQ_PREFIX}/include/liggghts-sq)
set(_sq_lib ${IBD_SQ_PREFIX}/lib/libliggghts_sq.so)
set(_sq_defs_file ${IBD_SQ_PREFIX}/share/liggghts-sq/defines.txt)
if(NOT EXISTS ${_sq_inc}/lammps.h OR NOT EXISTS ${_sq_lib} OR NOT EXISTS ${_sq_defs_file})
  message(WARNING "IBD_WITH_SQ_HOST: no superquadric LIGGGHTS host in ${IBD_SQ_PREFIX} "
                  "(run hosts/liggghts-sq/build.sh); liggghts-ibd-sq is not built")
  return()
endif()
find_package(MPI REQUIRED COMPONENTS CXX)

# The host's headers change class layouts with these flags: compile with exactly the host's set.
file(READ ${_sq_defs_file} _sq_defs)
string(STRIP "${_sq_defs}" _sq_defs)
separate_arguments(_sq_defs UNIX_COMMAND "${_sq_defs}")
list(TRANSFORM _sq_defs REPLACE "^-D" "")
foreach(_flag SUPERQUADRIC_ACTIVE_FLAG NONSPHERICAL_ACTIVE_FLAG)
  if(NOT _flag IN_LIST _sq_defs)
    message(FATAL_ERROR "${_sq_defs_file} lacks ${_flag}: not a superquadric host")
  endif()
endforeach()
message(STATUS "LIGGGHTS superquadric host: ${_sq_lib} (${_sq_inc}; ${_sq_defs})")

add_library(ibd_liggghts_sq_host SHARED IMPORTED)
set_target_properties(ibd_liggghts_sq_host PROPERTIES
  IMPORTED_LOCATION ${_sq_lib}
  IMPORTED_SONAME libliggghts_sq.so
  INTERFACE_INCLUDE_DIRECTORIES ${_sq_inc}          # imported: treated as SYSTEM
  INTERFACE_COMPILE_DEFINITIONS "${_sq_defs}")

set(_lig ${CMAKE_CURRENT_SOURCE_DIR}/../liggghts)
add_library(ibd_liggghts_sq STATIC
  ${_lig}/fix_args.cpp ${_lig}/restart_record.cpp ${_lig}/contact_exchange.cpp ${_lig}/fix_ibd_superquadric.cpp
  ${_lig}/fix_ibd_area_correction.cpp ${_lig}/thermal_walls.cpp ${_lig}/fix_ibd_properties.cpp
  ${_lig}/fix_ibd_error_estimate.cpp
  ${_lig}/sq_bodies.cpp ${_lig}/thermal_bodies.cpp ${_lig}/region_boundaries.cpp ${_lig}/vtk_series.cpp ${_lig}/sq_atoms.cpp ${_lig}/register.cpp ${_lig}/fix_ibd_timing.cpp)
target_include_directories(ibd_liggghts_sq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ibd_liggghts_sq PUBLIC ibd_core ibd_io ibd_liggghts_sq_host MPI::MPI_CXX
                      PRIVATE ibd_warnings)

add_executable(liggghts-ibd-sq ${_lig}/main.cpp)
target_link_libraries(liggghts-ibd-sq PRIVATE ibd_liggghts_sq ibd_warnings)
set_target_properties(liggghts-ibd-sq PROPERTIES INSTALL_RPATH ${IBD_SQ_PREFIX}/lib)
install(TARGETS liggghts-ibd-sq RUNTIME DESTINATION bin)
