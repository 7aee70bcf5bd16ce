# python/tumbler_io.py (the run-file reader) on a synthetic run file. Debian's h5py and numpy are
# installed for /usr/bin/python3 (scripts/setup.sh), not for a pyenv python3 on PATH.
add_test(NAME python_tumbler_io COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tumbler_io.py)
set_tests_properties(python_tumbler_io PROPERTIES LABELS fast TIMEOUT 60)
# Every dataset of a real run file (the pipeline's quick run) has units and a description.
add_test(NAME run_file_every_dataset_described
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/every_dataset_described.py
          ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5)
set_tests_properties(run_file_every_dataset_described PROPERTIES LABELS verify TIMEOUT 60
  FIXTURES_REQUIRED pipeline_run)
