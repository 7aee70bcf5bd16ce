# Fuzzing the input parsers (case files, drift-table CSV): tests/fuzz/README.md.
add_library(fuzz_inputs_target STATIC fuzz_inputs.cpp)
target_link_libraries(fuzz_inputs_target PUBLIC dem_case reduced PRIVATE tumbler_warnings)

# The deterministic mutator over the stated corpus: briefly in every test run (and so under the
# sanitizers), longer with TUMBLER_FUZZ_MUTATIONS=N or --mutations N.
add_executable(fuzz_inputs mutator_main.cpp mutator.cpp)
target_link_libraries(fuzz_inputs PRIVATE fuzz_inputs_target tumbler_warnings)
add_test(NAME fuzz_inputs_brief
  COMMAND fuzz_inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus --mutations 2000
          --failures ${CMAKE_CURRENT_BINARY_DIR}/fuzz-failures)
set_tests_properties(fuzz_inputs_brief PROPERTIES LABELS fast TIMEOUT 120
  PASS_REGULAR_EXPRESSION "fuzz total: [0-9]+ inputs tried, [0-9]+ refused, [0-9]+ accepted, 0 crashes"
  FAIL_REGULAR_EXPRESSION "INTERNAL ERROR|is refused:")

# libFuzzer (coverage-guided), with clang only: the `fuzz` preset (CMakePresets.json).
option(TUMBLER_LIBFUZZER "Build fuzz_inputs_libfuzzer (clang -fsanitize=fuzzer)" OFF)
if(TUMBLER_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TUMBLER_LIBFUZZER needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  add_executable(fuzz_inputs_libfuzzer libfuzzer_main.cpp)
  target_link_libraries(fuzz_inputs_libfuzzer PRIVATE fuzz_inputs_target tumbler_warnings)
  target_link_options(fuzz_inputs_libfuzzer PRIVATE -fsanitize=fuzzer)
endif()
