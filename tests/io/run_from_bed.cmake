# A settled bed saved by one run starts another (`tumbler run --save-bed`, then `--bed`): the
# second run (with another seed) does not fill or settle again, reads the same free surface (the
# same achieved fill, to the digit) and records where its bed came from. A bed that does not fit the case (another
# tumbler radius) is refused naming --bed, and nothing is left behind.
# Script mode: cmake -DTUMBLER=... -DCASE=... -DWORKDIR=... -P this file.
include(${CMAKE_CURRENT_LIST_DIR}/expect_refused.cmake)
file(READ ${CASE} text)
string(REGEX REPLACE "duration_s = [0-9.]+" "duration_s = 0.05" text "${text}")
string(REGEX REPLACE "settle_s = [0-9.]+" "settle_s = 0.1" text "${text}")
string(REPLACE "pictures = true" "pictures = false" text "${text}")
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR}/small)
file(WRITE ${WORKDIR}/short.toml "${text}")
# Another seed: a run that ignored --bed would fill and settle a different bed.
string(REPLACE "seed = 1" "seed = 2" reseeded "${text}")
file(WRITE ${WORKDIR}/reseeded.toml "${reseeded}")
string(REPLACE "radius_m = 0.02 " "radius_m = 0.017 " small "${text}")
file(WRITE ${WORKDIR}/small.toml "${small}")
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/short.toml --out ${WORKDIR}/a.h5 --quiet --save-bed ${WORKDIR}/bed.txt
  RESULT_VARIABLE rc OUTPUT_VARIABLE out_a ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORKDIR}/bed.txt)
  message(FATAL_ERROR "the first run did not save its bed:\n${err}")
endif()
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/reseeded.toml --out ${WORKDIR}/b.h5 --quiet --bed ${WORKDIR}/bed.txt
  RESULT_VARIABLE rc OUTPUT_VARIABLE out_b ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the run from the saved bed failed:\n${err}")
endif()
string(REGEX MATCH "achieved fill +[0-9.]+" fill_a "${out_a}")
string(REGEX MATCH "achieved fill +[0-9.]+" fill_b "${out_b}")
if(NOT fill_a OR NOT fill_a STREQUAL fill_b)
  message(FATAL_ERROR "the bed's free surface differs: '${fill_a}' against '${fill_b}'")
endif()
execute_process(COMMAND h5dump -a /bed ${WORKDIR}/b.h5 OUTPUT_VARIABLE bed_attr)
if(NOT bed_attr MATCHES "read from .*bed.txt")
  message(FATAL_ERROR "the run does not record its bed:\n${bed_attr}")
endif()
expect_refused("a bed from a 2 cm tumbler in a 1.7 cm one"
  "--bed .*bed.txt: particle [0-9]+ reaches .* outside tumbler.radius_m = 0.017"
  ${WORKDIR}/small ${WORKDIR}/small.toml --out ${WORKDIR}/small/c.h5 --bed ${WORKDIR}/bed.txt)
message(STATUS "${fill_a} from the run and from its saved bed; refused: ${refusal}")

# A damaged bed: a non-finite value, and two particles put on top of each other, are refused
# naming the line (the saved bed's first particle is on line 2, after its header).
file(STRINGS ${WORKDIR}/bed.txt bed_lines)
list(GET bed_lines 1 first)
list(GET bed_lines 2 second)
string(REGEX REPLACE "^([0-9]+ [^ ]+) [^ ]+" "\\1 1e999" nonfinite "${first}")
string(REGEX MATCH "^[0-9]+ [^ ]+ ([^ ]+ [^ ]+ [^ ]+)" _ "${first}")
set(first_position "${CMAKE_MATCH_1}")
string(REGEX REPLACE "^([0-9]+ [^ ]+) [^ ]+ [^ ]+ [^ ]+" "\\1 ${first_position}" on_top "${second}")
list(REMOVE_AT bed_lines 1)
list(INSERT bed_lines 1 "${nonfinite}")
string(REPLACE ";" "\n" text "${bed_lines}")
file(WRITE ${WORKDIR}/nonfinite-bed.txt "${text}\n")
file(MAKE_DIRECTORY ${WORKDIR}/nonfinite ${WORKDIR}/overlap)
expect_refused("a bed with a value that is not finite" "nonfinite-bed.txt:2: x = '1e999' is not a finite number"
  ${WORKDIR}/nonfinite ${WORKDIR}/reseeded.toml --out ${WORKDIR}/nonfinite/c.h5 --bed ${WORKDIR}/nonfinite-bed.txt)
file(STRINGS ${WORKDIR}/bed.txt bed_lines)
list(REMOVE_AT bed_lines 2)
list(INSERT bed_lines 2 "${on_top}")
string(REPLACE ";" "\n" text "${bed_lines}")
file(WRITE ${WORKDIR}/overlapping-bed.txt "${text}\n")
expect_refused("a bed with two particles on top of each other" "overlapping-bed.txt:2 and line 3: particles 0 and 1 overlap"
  ${WORKDIR}/overlap ${WORKDIR}/reseeded.toml --out ${WORKDIR}/overlap/c.h5 --bed ${WORKDIR}/overlapping-bed.txt)
file(REMOVE_RECURSE ${WORKDIR})
