# The study's carry-over across machines (scripts/study-state.sh): save, restore, never replace.
add_test(NAME study_state_round_trip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_state_test.sh ${CMAKE_SOURCE_DIR}/scripts/study-state.sh)
set_tests_properties(study_state_round_trip PROPERTIES LABELS fast TIMEOUT 60)

# The layers of docs/architecture.md: no include points up.
add_test(NAME layers_point_down COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layers_point_down PROPERTIES LABELS fast TIMEOUT 30)

# `cmake --install` installs the binary and the docs; the installed binary says its version.
if(NOT TUMBLER_FAST_TIER_ONLY)
  add_test(NAME install_binary_and_docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_binary_and_docs PROPERTIES LABELS verify TIMEOUT 60)
endif()
# Every command the README shows answers --help; every script it names exists and parses.
add_test(NAME readme_commands_answer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.sh
         $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(readme_commands_answer PROPERTIES LABELS fast TIMEOUT 60)
# scripts/bed_from_snapshot.py: a bed from the quick run's last snapshot, to the bit, that
# `tumbler run --bed` starts from; no overwrite without --force, never of a file that is not a bed.
if(NOT TUMBLER_FAST_TIER_ONLY)
  add_test(NAME bed_from_snapshot
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bed_from_snapshot_test.sh $<TARGET_FILE:tumbler>
            ${CMAKE_SOURCE_DIR}/scripts/bed_from_snapshot.py ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml
            ${CMAKE_BINARY_DIR}/test-output/pipeline-quick/run.h5)
  set_tests_properties(bed_from_snapshot PROPERTIES LABELS verify TIMEOUT 120 FIXTURES_REQUIRED pipeline_run)
endif()
# scripts/net_drift.py: the net axial drift per pass (the mirror-symmetry check of docs/results.md).
add_test(NAME net_drift_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/net_drift_test.sh ${CMAKE_SOURCE_DIR}/scripts/net_drift.py)
set_tests_properties(net_drift_script PROPERTIES LABELS fast TIMEOUT 30)
# scripts/state_drift.py: whether the drift depends on the composition (docs/reduced-model.md §13).
add_test(NAME state_drift_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/state_drift_test.sh ${CMAKE_SOURCE_DIR}/scripts/state_drift.py)
set_tests_properties(state_drift_script PROPERTIES LABELS fast TIMEOUT 30)
