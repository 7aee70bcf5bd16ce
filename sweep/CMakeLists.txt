# Parameter sweeps (docs/sweeps.md): a sweep file expanded into validated cases, run on this
# machine round robin or as a Slurm job array of our own engine, and collected into a table.
add_library(sweep
  src/sweep_file.cpp
  src/sweep_dir.cpp
  src/runner.cpp
  src/collect.cpp
  src/slurm.cpp
)
target_include_directories(sweep PUBLIC include)
target_link_libraries(sweep PUBLIC dem_tumbler PRIVATE pipeline reduced tomlplusplus::tomlplusplus Threads::Threads tumbler_warnings)
