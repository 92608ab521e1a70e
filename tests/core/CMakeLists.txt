foreach(t test_geometry test_operator test_verification test_contact test_economy test_sweep test_two_exponents
        test_generation test_phase_timer test_error_estimate test_properties)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ibd_core ibd_test_support GTest::gtest_main)
  gtest_discover_tests(${t} PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
endforeach()

# The particle pool and its CPU engine (pack/unpack, advance against ParticleSolver); the
# OpenCL engine is checked against it in tests/opencl.
add_executable(test_pool test_pool.cpp)
target_link_libraries(test_pool PRIVATE ibd_core ibd_test_support GTest::gtest_main)
gtest_discover_tests(test_pool PROPERTIES LABELS core TIMEOUT 60)

# One particle store: solvers as views of pool slots (slot moves, pool changes, engine in place).
add_executable(test_particle_store test_particle_store.cpp)
target_link_libraries(test_particle_store PRIVATE ibd_core ibd_test_support GTest::gtest_main)
gtest_discover_tests(test_particle_store PROPERTIES LABELS core TIMEOUT 60)

# ibd-solo's command line: bad arguments exit 2 naming the argument; JSON has its fields.
add_test(NAME ibd_solo_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_solo_cli.sh $<TARGET_FILE:ibd-solo>)
set_tests_properties(ibd_solo_cli PROPERTIES LABELS core)

# ibd-bench stops before allocating a pool that cannot fit (1e8 particles at 64^3: ~105 TB).
add_test(NAME ibd_bench_memory_check
         COMMAND $<TARGET_FILE:ibd-bench> --particles 100000000 --grid 64 --steps 1)
set_tests_properties(ibd_bench_memory_check PROPERTIES LABELS core
                     PASS_REGULAR_EXPRESSION "need [0-9.e+]+ GB \\(metric .*\\), only .* GB available .*stopped before allocating")

# The memory estimate (ibd/memory.hpp) against the measured peak resident memory, small grids:
# ibd-solo (euler, implicit) and ibd-bench (1 and 100 particles) at grids 16 and 24, each within
# 25 % (post/memory_table.py; grids 32-96 and 1000 particles: docs/hardening.md).
add_test(NAME memory_estimate_vs_rss
         COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/post/memory_table.py --build ${PROJECT_BINARY_DIR}
                 --grids 16 24 --particles 1 100 --tol 0.25)
# ibd-solo refuses a grid that cannot fit before allocating (grid 600, double: ~200 GB) and
# turns a std::bad_alloc that the check could not foresee (an address-space limit) into an ERROR.
add_test(NAME ibd_solo_memory_check
         COMMAND $<TARGET_FILE:ibd-solo> --shape 1,1,1,2 --grid 600 --init 1 --t-end 1)
add_test(NAME ibd_solo_bad_alloc_caught
         COMMAND bash -c "ulimit -v 200000 && exec $<TARGET_FILE:ibd-solo> --shape 1,1,1,2 --grid 64 --init 1 --t-end 1e-9")
set_tests_properties(memory_estimate_vs_rss ibd_solo_memory_check ibd_solo_bad_alloc_caught PROPERTIES LABELS core TIMEOUT 120)
set_tests_properties(ibd_solo_memory_check PROPERTIES
                     PASS_REGULAR_EXPRESSION "ERROR: --grid 600: .*need [0-9.e+]+ GB \\(metric .*stopped before allocating")
set_tests_properties(ibd_solo_bad_alloc_caught PROPERTIES
                     PASS_REGULAR_EXPRESSION "ERROR: out of memory \\(std::bad_alloc\\)")

# Thermal runaway of a sphere with a zero-order Arrhenius source (post/runaway_map.py --quick,
# docs/sources.md): delta_c with a Dirichlet surface within 2 % of Frank-Kamenetskii's 3.322, and
# at Bi = 0.01 within 3 % of the lumped (Semenov) 3 Bi / e.
add_test(NAME runaway_map_quick
         COMMAND ${IBD_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/post/runaway_map.py --solo $<TARGET_FILE:ibd-solo> --quick)
set_tests_properties(runaway_map_quick PROPERTIES LABELS core TIMEOUT 120)
