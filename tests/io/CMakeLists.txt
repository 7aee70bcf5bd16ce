# I/O: case files, run files (HDF5 + XDMF), pictures, the geometry reference command.
tumbler_gtest(io_case_file_test SOURCES case_file_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_case_roundtrip_test SOURCES case_roundtrip_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_run_file_test SOURCES run_file_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_pictures_test SOURCES pictures_test.cpp LIBS dem LABEL fast TIMEOUT 120)
# The geometric reference at 50 % fill, against the closed form for a hemispherical bed: the
# band boundary x* = 2 sin 10° R solves 3ξ − ξ³ = 1 (equal volumes), and eq. (1) then gives
# I = ±0.4099776046… (docs/case-files.md).
tumbler_cli_test(io_geometry_json ARGS geometry --fill 0.5 --json LABEL fast TIMEOUT 60)
set_tests_properties(io_geometry_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"i_lsl\": 0\\.40997760[0-9]*,\n  \"i_sls\": -0\\.40997760")
tumbler_gtest(io_shipped_cases_test SOURCES shipped_cases_test.cpp LIBS dem LABEL fast TIMEOUT 60)
target_compile_definitions(io_shipped_cases_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tumbler_gtest(io_crash_test SOURCES crash_test.cpp LIBS dem LABEL fast TIMEOUT 60)
# End-to-end checks of `tumbler run` on edited copies of the CI case, as CMake scripts.
function(tumbler_run_script_test name script)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DTUMBLER=$<TARGET_FILE:tumbler>
            -DCASE=${CMAKE_SOURCE_DIR}/cases/ci-smooth.toml
            -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES LABELS fast TIMEOUT 120)
endfunction()
tumbler_run_script_test(io_run_refuses_bad_case run_refuses_bad_case.cmake)
tumbler_run_script_test(io_run_progress_line run_progress_line.cmake)
tumbler_run_script_test(io_run_side_outputs run_side_outputs.cmake)
tumbler_run_script_test(io_run_from_bed run_from_bed.cmake)
tumbler_run_script_test(io_run_trim_to_fill run_trim_to_fill.cmake)
add_test(NAME io_writers_replace_only_their_own
  COMMAND ${CMAKE_COMMAND} -DTUMBLER=$<TARGET_FILE:tumbler> -DDRIFT=${CMAKE_SOURCE_DIR}/cases/reduced/closure_f30.csv
          -DTHEIR_PNG=${CMAKE_SOURCE_DIR}/docs/figures/paraview_study_smooth_f30_s1_100s.png
          -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/io_writers_replace_only_their_own
          -P ${CMAKE_CURRENT_SOURCE_DIR}/writers_replace_only_their_own.cmake)
set_tests_properties(io_writers_replace_only_their_own PROPERTIES LABELS fast TIMEOUT 120)
