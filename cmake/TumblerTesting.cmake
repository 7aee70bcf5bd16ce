# Test helpers. Every test gets a label (tier) and a TIMEOUT; tests are listed by name, never globbed.
#   fast    unit and property tests, seconds; also run under the sanitizer preset
#   verify  verification cases against analytic references, and their injected-fault twins
#   long    long studies; skipped by the default test run (ctest -L long to run them)

# tumbler_gtest(NAME SOURCES a.cpp b.cpp LIBS dem [LABEL fast] [TIMEOUT 120])
function(tumbler_gtest name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL fast)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main rapidcheck rapidcheck_gtest
    tumbler_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT})
endfunction()

# tumbler_cli_test(NAME ARGS ... [LABEL verify] [TIMEOUT 300] [WILL_FAIL])
# Runs the front end. WILL_FAIL marks an injected-fault run: it passes only if the suite ran to
# its end and reported at least one failed check (a crash does not count as catching the fault).
function(tumbler_cli_test name)
  cmake_parse_arguments(T "WILL_FAIL" "LABEL;TIMEOUT" "ARGS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL verify)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND tumbler ${T_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT})
  if(T_WILL_FAIL)
    set_tests_properties(${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "[0-9]+ passed, [1-9][0-9]* failed")
  endif()
endfunction()
