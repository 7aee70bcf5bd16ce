# Benchmarks: their own targets, never run by ctest (speed lives here, not in tests).
find_package(benchmark REQUIRED)

# Reduced model: one prediction on one core; a sweep of 1000 predictions on all cores.
add_executable(reduced_bench reduced_bench.cpp)
target_link_libraries(reduced_bench PRIVATE reduced benchmark::benchmark tumbler_warnings)
