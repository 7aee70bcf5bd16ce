# End to end: `tumbler run` on a broken case exits non-zero with the key, value and range in its
# message and leaves nothing in the output directory: 24 distinct mistakes (unknown, misspelt and
# missing keys, wrong types, values out of range, keys that contradict each other, a rough wall
# whose holes a particle could pass, a syntax error). Each mistake is made by editing a copy of
# the shipped CI case. (No brackets in the patterns: they would break CMake list splitting.) Script mode: cmake -DTUMBLER=... -DCASE=... -DWORKDIR=... -P this file.
include(${CMAKE_CURRENT_LIST_DIR}/expect_refused.cmake)
file(READ ${CASE} good)
set(mistakes
  "fill = 0.3|fill = 1.3|tumbler.fill = 1.3: must be in .0, 0.95."
  "fill = 0.3|fill = \"half\"|tumbler.fill = \"half\".*wrong type"
  "fill = 0.3|fill = = 0.3|TOML syntax error"
  "rpm = 15|rpm = 15\ncolour = \"red\"|tumbler.colour = \"red\": unknown key"
  "rpm = 15\n|# rpm left out\n|tumbler.rpm: missing.*.0, 60."
  "rpm = 15|rpm = -3|tumbler.rpm = -3: must be in .0, 60."
  "radius_m = 0.02|radius = 0.02|tumbler.radius = 0.02: unknown key"
  "wall = \"smooth\"|wall = \"bumpy\"|tumbler.wall = \"bumpy\".*\"smooth\", \"rough\""
  "wall = \"smooth\"|wall = \"rough\"|tumbler.wall_particle_d_mm: missing"
  "wall = \"smooth\"|wall = \"rough\"\nwall_particle_d_mm = 10|tumbler.wall_particle_d_mm = 10: this rough wall's largest hole passes"
  "restitution = 0.87|restitution = 1.5|contact.restitution = 1.5: must be in .0, 1."
  "dt_ratio = 20|dt_ratio = 2|contact.dt_ratio = 2: must be in .5, 10000."
  "tangential = \"cundall-strack\"|tangential = \"sign\"|contact.tangential = \"sign\""
  "density = 1308|density = 0|particles.density = 0: must be in .100, 20000."
  "d_mm = 2\n|d_mm = 5\n|particles.small.d_mm = 5.*less than particles.large.d_mm = 4"
  "threads = 1|threads = 0|run.threads = 0: must be in .1, 256."
  "threads = 1|threads = 2.5|run.threads = 2.5.*integer"
  "seed = 1|seed = -1|run.seed = -1"
  "series_interval_s = 0.01|series_interval_s = 1e-7|output.series_interval_s = 1e-07.*time step"
  "duration_s = |duration_s = 1e-9 #|run.duration_s = 1e-09: must be at least the time step"
  "fill = 0.3|fill = 1e-6|gives 0 small and 0 large particles .tumbler.fill = 1e-06"
  "pictures = true|pictures = \"yes\"|output.pictures = \"yes\".*true or false"
  "packing_fraction = 0.6|packing_fraction = 0.6\ntrim_to_fill = 1|particles.trim_to_fill = 1.*true or false"
  "name = \"ci-smooth\"|name = \"my scene\"|case.name = \"my scene\"")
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
  expect_refused("'${to}'" "${expected}" ${WORKDIR}/out ${WORKDIR}/bad.toml --out ${WORKDIR}/out/run.h5)
  message(STATUS "refused '${to}': ${refusal}")
endforeach()
file(REMOVE_RECURSE ${WORKDIR})
