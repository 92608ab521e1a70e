# Test support shared by every area: ibd_test.hpp (fields, differences, runs and the sphere
# series error of a solver), pool_fixture.hpp (a mixed pool), embedded_liggghts.hpp (LIGGGHTS
# inside a test: a quiet instance, shared material lines) and the MPI gtest main of the tests
# that embed LIGGGHTS. The Python side (running decks, reading thermo and dumps) is
# post/liggghts_io.py.
add_library(ibd_test_support INTERFACE)
target_include_directories(ibd_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ibd_test_support INTERFACE GTest::gtest)

find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(ibd_test_mpi_main STATIC mpi_main.cpp)
  target_link_libraries(ibd_test_mpi_main PUBLIC ibd_test_support GTest::gtest MPI::MPI_CXX)
endif()

# ibd_gtest(NAME LABEL LIBRARIES...): the gtest executable NAME from NAME.cpp, linked to LIBRARIES
# (with the main they bring: GTest::gtest_main or ibd_test_mpi_main), its tests discovered under
# LABEL. (A function, so every area's CMakeLists.txt can call it.)
function(ibd_gtest name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
