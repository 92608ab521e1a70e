# OpenCL backend: device selection, program cache, the resident/swapped pool engine.
find_package(OpenCL QUIET)
if(NOT OpenCL_FOUND)
  message(WARNING "IBD_WITH_OPENCL=ON but no OpenCL headers/ICD loader were found "
                  "(apt: ocl-icd-opencl-dev opencl-clhpp-headers); building without OpenCL")
  return()
endif()

add_library(ibd_opencl STATIC device.cpp program.cpp engine.cpp)
target_include_directories(ibd_opencl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ibd_opencl PUBLIC ibd_core OpenCL::OpenCL PRIVATE ibd_warnings)
# The .cl files are read at run time from here unless $IBD_KERNEL_DIR says otherwise.
target_compile_definitions(ibd_opencl PRIVATE IBD_KERNEL_SOURCE_DIR="${IBD_KERNEL_DIR}"
                                              CL_HPP_TARGET_OPENCL_VERSION=120)
target_compile_definitions(ibd_opencl PUBLIC IBD_HAVE_OPENCL=1)
# The Khronos C++ bindings deprecate nothing we use, but OpenCL 1.2 targets warn on some headers.
target_compile_options(ibd_opencl PRIVATE -Wno-ignored-attributes)
