# End to end: `tumbler run` on a broken case exits non-zero with the key, value and range in its
# message and leaves nothing in the output directory. Each mistake is made by editing a copy of
# the shipped CI case. (No brackets in the patterns: they would break CMake list splitting.) Script mode: cmake -DTUMBLER=... -DCASE=... -DWORKDIR=... -P this file.
file(READ ${CASE} good)
set(mistakes
  "fill = 0.3|fill = 1.3|tumbler.fill = 1.3: must be in .0, 0.95."
  "rpm = 15|rpm = 15\ncolour = \"red\"|tumbler.colour = \"red\": unknown key"
  "restitution = 0.87|restitution = 1.5|contact.restitution = 1.5: must be in .0, 1."
  "wall = \"smooth\"|wall = \"rough\"|tumbler.wall_particle_d_mm: missing")
foreach(m IN LISTS mistakes)
  string(REPLACE "|" ";" parts "${m}")
  list(GET parts 0 from)
  list(GET parts 1 to)
  list(GET parts 2 expected)
  string(REPLACE "${from}" "${to}" bad "${good}")
  if(bad STREQUAL good)
    message(FATAL_ERROR "the CI case lacks '${from}'")
  endif()
  file(REMOVE_RECURSE ${WORKDIR})
  file(MAKE_DIRECTORY ${WORKDIR}/out)
  file(WRITE ${WORKDIR}/bad.toml "${bad}")
  execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/bad.toml --out ${WORKDIR}/out/run.h5 --quiet
    WORKING_DIRECTORY ${WORKDIR}/out RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "tumbler run accepted '${to}'")
  endif()
  if(NOT err MATCHES "${expected}")
    message(FATAL_ERROR "for '${to}' the message lacks '${expected}':\n${err}")
  endif()
  file(GLOB left ${WORKDIR}/out/*)
  if(left)
    message(FATAL_ERROR "tumbler run on a bad case left files behind: ${left}")
  endif()
  message(STATUS "refused '${to}': ${err}")
endforeach()
file(REMOVE_RECURSE ${WORKDIR})
