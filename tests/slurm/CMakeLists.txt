# Against a real Slurm (scripts/setup.sh --slurm; `ctest --preset slurm`, not in CI): the sweep's
# job array requeues itself to the end and equals local runs (docs/sweeps.md).
add_test(NAME sweep_on_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_on_slurm.sh $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR}/cases/ci-smooth.toml)
set_tests_properties(sweep_on_slurm PROPERTIES LABELS slurm TIMEOUT 1200)
add_test(NAME slurm_requeue_demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/requeue_demo.sh)
set_tests_properties(slurm_requeue_demo PROPERTIES LABELS slurm TIMEOUT 600)
