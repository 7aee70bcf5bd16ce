# The agreement study's settings and DEM-result reading (pipeline/).
tumbler_gtest(app_agreement_test SOURCES agreement_test.cpp LIBS pipeline dem LABEL fast TIMEOUT 60)
target_compile_definitions(app_agreement_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The pipeline's quick mode on a tiny smooth scene (about 1 min on 2 cores), and the agreement
# study's quick mode on a smooth and a rough tiny scene (about 2.5 min): CI-tier soft contact.
tumbler_cli_test(pipeline_quick ARGS pipeline ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml
  --quick --force --quiet --out-dir ${CMAKE_BINARY_DIR}/test-output/pipeline-quick LABEL verify TIMEOUT 300)
set_tests_properties(pipeline_quick PROPERTIES PASS_REGULAR_EXPRESSION "report: .*report.md")
tumbler_cli_test(verify_agreement_quick ARGS verify agreement --quick
  --cases ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-rough.toml
  --out-dir ${CMAKE_BINARY_DIR}/test-output/agreement-quick LABEL verify TIMEOUT 600)

# --runs takes several folders (a study spans sweep folders): the rows of both, in the order given
# (each row is named by its file, run.h5 in both: the walls tell them apart).
set_tests_properties(verify_agreement_quick PROPERTIES FIXTURES_SETUP agreement_quick_runs)
tumbler_cli_test(verify_agreement_runs_of_two_folders ARGS verify agreement
  --runs ${CMAKE_BINARY_DIR}/test-output/agreement-quick/pipeline-smooth ${CMAKE_BINARY_DIR}/test-output/agreement-quick/pipeline-rough
  LABEL verify TIMEOUT 120)
set_tests_properties(verify_agreement_runs_of_two_folders PROPERTIES FIXTURES_REQUIRED agreement_quick_runs
  PASS_REGULAR_EXPRESSION "\\| run \\| smooth [^\n]*\n\\| run \\| rough 2 mm ")

# A state source lends its departures to the other run of its bed ("borrowed"), not to itself:
# the CSV has one borrowed row, the smooth run's, with a prediction.
set(_borrowed_csv ${CMAKE_BINARY_DIR}/test-output/agreement-borrowed.csv)
add_test(NAME verify_agreement_borrows_state COMMAND bash -c
  "\"$0\" verify agreement --runs \"$1/pipeline-smooth\" \"$1/pipeline-rough\" --state-source \"$1/pipeline-rough/run.h5\" --csv \"$2\" --force > /dev/null && test \"$(grep -c ',borrowed,' \"$2\")\" = 1 && grep ',borrowed,' \"$2\" | grep -Eq '^run,0.02,smooth,.*,borrowed,(true|false),(SLS|LSL|none),'"
  $<TARGET_FILE:tumbler> ${CMAKE_BINARY_DIR}/test-output/agreement-quick ${_borrowed_csv})
set_tests_properties(verify_agreement_borrows_state PROPERTIES LABELS verify TIMEOUT 120 FIXTURES_REQUIRED agreement_quick_runs)

# `tumbler predict --drift RUN.h5` takes the bed from the run file (R = 2 cm here, not the 7 cm
# default), refuses an option that contradicts it, and takes one with --override, saying so.
set_tests_properties(pipeline_quick PROPERTIES FIXTURES_SETUP pipeline_run)
set(_pipeline_run ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5)
tumbler_cli_test(predict_takes_the_run_files_bed ARGS predict --drift ${_pipeline_run} LABEL verify TIMEOUT 60)
set_tests_properties(predict_takes_the_run_files_bed PROPERTIES FIXTURES_REQUIRED pipeline_run
  PASS_REGULAR_EXPRESSION "R = 0.02 m.*R from run file \\(case tumbler.radius_m\\); f from run file \\(achieved_fill")
# A run file's /drift_state goes through the model by state (docs/reduced-model.md §13).
tumbler_cli_test(predict_by_state_from_a_run_file ARGS predict --drift ${_pipeline_run} --drift-group drift_state
  LABEL verify TIMEOUT 60)
set_tests_properties(predict_by_state_from_a_run_file PROPERTIES FIXTURES_REQUIRED pipeline_run
  PASS_REGULAR_EXPRESSION "pattern +SLS.*drift +by state, nodes c_large = [^\n]*kept [1-5] with rows of >= 30 passes")
add_test(NAME predict_state_departures_of_another_bed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/state_departures_bed_test.sh
  $<TARGET_FILE:tumbler> ${_pipeline_run})
set_tests_properties(predict_state_departures_of_another_bed PROPERTIES LABELS verify TIMEOUT 60 FIXTURES_REQUIRED pipeline_run)
tumbler_cli_test(predict_refuses_a_radius_the_run_file_contradicts ARGS predict --drift ${_pipeline_run} --radius 0.07
  LABEL verify TIMEOUT 60)
set_tests_properties(predict_refuses_a_radius_the_run_file_contradicts PROPERTIES FIXTURES_REQUIRED pipeline_run
  PASS_REGULAR_EXPRESSION "--radius = 0.07 disagrees with .*run.h5: case tumbler.radius_m = 0.02; drop --radius")
tumbler_cli_test(predict_override_says_what_it_overrode ARGS predict --drift ${_pipeline_run} --fill 0.35 --override
  LABEL verify TIMEOUT 60)
set_tests_properties(predict_override_says_what_it_overrode PROPERTIES FIXTURES_REQUIRED pipeline_run
  PASS_REGULAR_EXPRESSION "f = 0.35.*f from --fill, overriding the run file's 0.3")

# `tumbler --version` prints the revision and the build flags.
tumbler_cli_test(tumbler_version ARGS --version LABEL fast TIMEOUT 30)
set_tests_properties(tumbler_version PROPERTIES PASS_REGULAR_EXPRESSION "^tumbler [^ ]+ \\([A-Za-z]+, [A-Za-z]+ [0-9.]+, .*-ffp-contract=")

# Every --json output (geometry, collide, predict, phase, verify, bench, run, combine) is strict
# JSON from nlohmann-json, and keys that name a time end in _s (tests/app/check_json.py).
add_test(NAME json_outputs_are_strict
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/json_outputs.sh $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/json_outputs)
set_tests_properties(json_outputs_are_strict PROPERTIES LABELS fast TIMEOUT 300)

# `tumbler sweep` on this machine: expand, run in chunks (each point equal to a one-go run), a
# failing point kept apart, status, collect, the Slurm script, refusals (tests/app/sweep_local.sh).
add_test(NAME sweep_runs_here
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_local.sh $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR}/cases/ci-smooth.toml
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_local)
set_tests_properties(sweep_runs_here PROPERTIES LABELS verify TIMEOUT 600)
# The shipped sweeps expand into valid cases (and their points keep the names the runs under way
# have).
foreach(sweep study/sweep paper-study/sweep lsl-study/sweep lsl-study/r5)
  string(REPLACE "/" "_" _name ${sweep})
  add_test(NAME shipped_sweep_${_name} COMMAND tumbler sweep expand ${CMAKE_SOURCE_DIR}/cases/${sweep}.toml
           --out-dir ${CMAKE_CURRENT_BINARY_DIR}/shipped_sweeps/${_name} --force)
  set_tests_properties(shipped_sweep_${_name} PROPERTIES LABELS fast TIMEOUT 60)
endforeach()
set_tests_properties(shipped_sweep_study_sweep PROPERTIES PASS_REGULAR_EXPRESSION "^8 points")
set_tests_properties(shipped_sweep_paper-study_sweep PROPERTIES PASS_REGULAR_EXPRESSION "^2 points")
set_tests_properties(shipped_sweep_lsl-study_sweep PROPERTIES PASS_REGULAR_EXPRESSION "^6 points")
# `tumbler plot` draws every figure of a real run file through python/tumbler_plot.py.
add_test(NAME plot_the_quick_run
  COMMAND tumbler plot ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/plot --force)
set_tests_properties(plot_the_quick_run PROPERTIES LABELS verify TIMEOUT 120 FIXTURES_REQUIRED pipeline_run
  PASS_REGULAR_EXPRESSION "wrote .*run_surface.png.*wrote .*run_section.png.*wrote .*run_index.png.*wrote .*run_drift.png.*wrote .*run_spacetime.png")
