# expect_refused(WHAT PATTERN DIR ARGS...): `tumbler run ARGS --quiet`, started in DIR, must fail
# with a message matching PATTERN and leave DIR empty. The message is left in `refusal`.
function(expect_refused what pattern dir)
  execute_process(COMMAND ${TUMBLER} run ${ARGN} --quiet WORKING_DIRECTORY ${dir}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "tumbler run accepted ${what}")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "for ${what} the message lacks '${pattern}':\n${err}")
  endif()
  file(GLOB left ${dir}/*)
  if(left)
    message(FATAL_ERROR "tumbler run on ${what} left files behind: ${left}")
  endif()
  set(refusal "${err}" PARENT_SCOPE)
endfunction()
