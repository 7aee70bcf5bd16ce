# Benchmarks: their own targets, never run by ctest (speed lives here, not in tests).

# The throughput driver of `tumbler bench` (named scenes, time split, memory per particle).
add_library(bench_throughput src/throughput.cpp src/bench_options.cpp)
target_include_directories(bench_throughput PUBLIC include)
target_link_libraries(bench_throughput PUBLIC dem_peers PRIVATE nlohmann_json::nlohmann_json tumbler_warnings)

# The sanitizer preset builds only what the fast tier runs: the driver, not the benchmarks.
if(TUMBLER_FAST_TIER_ONLY)
  return()
endif()
find_package(benchmark REQUIRED)

# Reduced model: one prediction on one core; a sweep of 1000 predictions on all cores.
add_executable(reduced_bench reduced_bench.cpp)
target_link_libraries(reduced_bench PRIVATE reduced benchmark::benchmark tumbler_warnings)

# DEM kernels: one contact-law evaluation, a cell-list build and one step of the scaled scene
# from the shared settled bed (bench/data/lammps, found from the source tree).
add_executable(dem_kernels_bench dem_kernels_bench.cpp)
target_link_libraries(dem_kernels_bench PRIVATE dem bench_throughput benchmark::benchmark tumbler_warnings)
target_compile_definitions(dem_kernels_bench PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Periodic re-sort: how fast a re-sorted run leaves the unsorted one, against seed-to-seed noise.
add_executable(resort_divergence resort_divergence.cpp)
target_link_libraries(resort_divergence PRIVATE dem tumbler_warnings)

# The host's ceiling for two threads in lock step: equal fixed work between barriers.
add_executable(lockstep_floor lockstep_floor.cpp)
target_link_libraries(lockstep_floor PRIVATE OpenMP::OpenMP_CXX tumbler_warnings)

# Two cores or two hyperthreads of one: throughput-bound against latency-bound work side by side.
add_executable(core_probe core_probe.cpp)
target_link_libraries(core_probe PRIVATE OpenMP::OpenMP_CXX tumbler_warnings)

# What a cache line costs to move between the two cores: one hand-off, and a block read.
add_executable(line_pingpong line_pingpong.cpp)
target_link_libraries(line_pingpong PRIVATE OpenMP::OpenMP_CXX tumbler_warnings)
