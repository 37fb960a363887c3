# Benchmarks (Google Benchmark, manual timing fenced around the timed region, rates as counters).
# Every benchmark also runs at a tiny size under ctest (label unit) so that it cannot rot.
find_package(benchmark REQUIRED)
add_executable(rubble-bench BenchMain.cpp bench_core.cpp bench_gravity.cpp bench_contact.cpp bench_analysis.cpp)
target_link_libraries(rubble-bench PRIVATE rubble_core rubble_kernels rubble_tree rubble_contact rubble_pile benchmark::benchmark)
rubble_project_warnings(rubble-bench)
# The leapfrog's passes as the run compiles them (core/app/run/CMakeLists.txt; the contact kernels
# and the tree walk come compiled so from their libraries).
rubble_native_sources(bench_core.cpp)
set(_threads "")
if(Kokkos_ENABLE_OPENMP)
  set(_threads --kokkos-threads=2)
endif()
add_test(NAME perf_tiny COMMAND rubble-bench --tiny ${_threads} --benchmark_min_time=0.01)
set_tests_properties(perf_tiny PROPERTIES LABELS unit ENVIRONMENT "OMP_PROC_BIND=false")

# scripts/peer-bench end to end at a tiny size with rubble alone (the peers are not needed for the
# suite): bed generation, settling, the run, the loop-time parse and the JSON, so that it cannot rot.
add_test(NAME peer_bench_tiny
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/peer-bench --sizes 200 --repeats 1 --workers 1
                 --steps 20 --codes rubble --rubble $<TARGET_FILE:rubble>
                 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/peer-bench-tiny
                 --results-dir ${CMAKE_CURRENT_BINARY_DIR}/peer-bench-tiny/results)
set_tests_properties(peer_bench_tiny PROPERTIES LABELS unit ENVIRONMENT "OMP_PROC_BIND=false")

# The machine's cache levels and memory rate as a kernel sees them (docs/performance.md).
add_executable(rubble-memory-probe memory_probe.cpp)
rubble_project_warnings(rubble-memory-probe)
add_test(NAME memory_probe_tiny COMMAND rubble-memory-probe --max-mb 1 --cores)
set_tests_properties(memory_probe_tiny PROPERTIES LABELS unit)
