# python/tumbler_io.py (the run-file reader) on a synthetic run file. Debian's h5py and numpy are
# installed for /usr/bin/python3 (scripts/setup.sh), not for a pyenv python3 on PATH.
add_test(NAME python_tumbler_io COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tumbler_io.py)
set_tests_properties(python_tumbler_io PROPERTIES LABELS fast TIMEOUT 60)
# A real run file (the pipeline's quick run) and a prediction from its early drift explain
# themselves: units and descriptions, variable-length UTF-8 strings, every summary group, t = 0
# and the final state, one vocabulary for the DEM and the reduced model.
add_test(NAME prediction_file_of_the_quick_run
  COMMAND tumbler predict --drift ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5 --drift-group drift_early
          --out ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/prediction.h5 --force)
set_tests_properties(prediction_file_of_the_quick_run PROPERTIES LABELS verify TIMEOUT 60
  FIXTURES_REQUIRED pipeline_run FIXTURES_SETUP prediction_file)
add_test(NAME run_file_every_dataset_described
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/every_dataset_described.py
          --run ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5
          --prediction ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/prediction.h5)
set_tests_properties(run_file_every_dataset_described PROPERTIES LABELS verify TIMEOUT 60
  FIXTURES_REQUIRED "pipeline_run;prediction_file")
# python/tumbler_plot.py: every figure of real run files (two short seeds it runs itself), the
# mark, the refusals, the seeds' band and the space-time array against the file.
add_test(NAME python_tumbler_plot COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tumbler_plot.py)
set_tests_properties(python_tumbler_plot PROPERTIES LABELS verify TIMEOUT 300 ENVIRONMENT "TUMBLER_BIN=$<TARGET_FILE:tumbler>")
