tumbler_gtest(scene_geometry_test SOURCES scene_geometry_test.cpp LIBS dem reduced LABEL fast TIMEOUT 120)

add_test(NAME scene_resume_after_kill
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:tumbler>
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume.toml)
set_tests_properties(scene_resume_after_kill PROPERTIES LABELS verify TIMEOUT 600)
# Killed right after the checkpoint taken before rotation: the resume starts at t = 0 with the
# t = 0 profile already in its file (the drift by state must still bin by it).
add_test(NAME scene_resume_from_the_start_of_rotation
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:tumbler>
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume.toml)
set_tests_properties(scene_resume_from_the_start_of_rotation PROPERTIES LABELS verify TIMEOUT 600
  ENVIRONMENT KILL_DELAY=0)
add_test(NAME scene_resume_with_new_skin_and_threads
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:tumbler>
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume.toml ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume-new-skin.toml)
set_tests_properties(scene_resume_with_new_skin_and_threads PROPERTIES LABELS verify TIMEOUT 600)
add_test(NAME scene_resume_while_settling
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_after_kill.sh $<TARGET_FILE:tumbler>
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume-settling.toml)
set_tests_properties(scene_resume_while_settling PROPERTIES LABELS verify TIMEOUT 600
  ENVIRONMENT KILL_WHILE_SETTLING=1)
# --stop-after 0.25 s, a few stops in each phase as a study makes them (the rotation takes about
# 1 s of wall time, so a stop after 1 s would fall inside it on slower code only), and
# 1e-4 s: a stop at every chunk point of the settle and of the rotation, the first one before the
# rotation's first sample.
foreach(stop 0.25 0.0001)
  add_test(NAME scene_stop_after_${stop}_and_resume
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stop_after_resume.sh $<TARGET_FILE:tumbler>
            ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume-settling.toml ${stop})
  set_tests_properties(scene_stop_after_${stop}_and_resume PROPERTIES LABELS verify TIMEOUT 900)
endforeach()
# `tumbler run --extend`: a finished run extended from its final restart equals one longer run
# bit for bit (series, drift tables, trajectories, the final snapshot, the results).
add_test(NAME scene_extend_matches_longer_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/extend_matches_longer_run.sh $<TARGET_FILE:tumbler>
          ${CMAKE_SOURCE_DIR}/cases/ci-smooth.toml ${CMAKE_CURRENT_BINARY_DIR}/extend)
set_tests_properties(scene_extend_matches_longer_run PROPERTIES LABELS fast TIMEOUT 300)
add_test(NAME scene_output_guards
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_guards.sh $<TARGET_FILE:tumbler>
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/resume-settling.toml)
set_tests_properties(scene_output_guards PROPERTIES LABELS verify TIMEOUT 600)
tumbler_gtest(scene_checkpoint_integrity_test SOURCES checkpoint_integrity_test.cpp LIBS dem LABEL fast TIMEOUT 300)
tumbler_gtest(scene_combine_test SOURCES combine_test.cpp LIBS dem LABEL fast TIMEOUT 60)
if(NOT TUMBLER_FAST_TIER_ONLY)
  tumbler_gtest(scene_run_test SOURCES scene_run_test.cpp LIBS dem LABEL verify TIMEOUT 900)
  # The same tests with the paper's contact (Δt_c = 1e-4 s, Δt = Δt_c/50): the long tier.
  tumbler_gtest(scene_run_paper_test SOURCES scene_run_test.cpp LIBS dem LABEL long TIMEOUT 7200)
  target_compile_definitions(scene_run_paper_test PRIVATE TUMBLER_PAPER_TIER)
endif()
tumbler_gtest(scene_drift_test SOURCES drift_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(scene_drift_window_test SOURCES drift_window_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(scene_trajectory_test SOURCES trajectory_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(scene_resort_consumers_test SOURCES resort_consumers_test.cpp LIBS dem LABEL fast TIMEOUT 120)
