# Every writer follows the one rule (dem/io/outputs.hpp, docs/reliability.md): without --force an
# existing output is refused; with it, a file this command wrote is replaced, and another
# program's file, a folder or the command's own input is refused and left as it was; a missing
# folder is created. predict (--out, --plots), phase (--out, --csv) and verify agreement
# (--csv) here; run, pipeline and combine in their own tests.
# Script mode: cmake -DTUMBLER=... -DDRIFT=... -DTHEIR_PNG=... -DWORKDIR=... -P this file.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
configure_file(${DRIFT} ${WORKDIR}/drift.csv COPYONLY)
file(WRITE ${WORKDIR}/theirs.h5 "someone else's file")
file(WRITE ${WORKDIR}/theirs.csv "a,b\n1,2\n")
file(MAKE_DIRECTORY ${WORKDIR}/pics_profiles.png)
# Another program's picture (ParaView's, tEXt Application = ParaView): a PNG, but not one this
# program wrote (not docs/figures/agreement_iinf.png, which scripts/agreement_plot.py marks as ours).
configure_file(${THEIR_PNG} ${WORKDIR}/theirs.png COPYONLY)

function(expect_ok what)
  execute_process(COMMAND ${TUMBLER} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed:\n${out}\n${err}")
  endif()
endfunction()
function(expect_refused what pattern)
  execute_process(COMMAND ${TUMBLER} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what} was not refused with '${pattern}':\n${out}\n${err}")
  endif()
endfunction()

set(predict predict --drift ${WORKDIR}/drift.csv --radius 0.07 --fill 0.3)
expect_ok("predict into a new folder" ${predict} --out ${WORKDIR}/new/sub/p.h5 --plots ${WORKDIR}/new/sub/p)
foreach(f new/sub/p.h5 new/sub/p_profiles.png new/sub/p_index.png)
  if(NOT EXISTS ${WORKDIR}/${f})
    message(FATAL_ERROR "predict did not write ${f}")
  endif()
endforeach()
expect_refused("predict onto its earlier output" "p.h5 exists; refusing to overwrite it .use --force" ${predict} --out ${WORKDIR}/new/sub/p.h5)
expect_refused("predict onto its earlier plots" "p_profiles.png exists" ${predict} --plots ${WORKDIR}/new/sub/p)
expect_ok("predict --force onto its earlier output and plots" ${predict} --out ${WORKDIR}/new/sub/p.h5 --plots ${WORKDIR}/new/sub/p --force)
expect_refused("predict --force onto another program's file" "theirs.h5 exists and was not written by tumbler" ${predict} --out ${WORKDIR}/theirs.h5 --force)
expect_refused("predict --force onto its own drift table" "drift.csv is an input of this command" ${predict} --out ${WORKDIR}/drift.csv --force)
expect_refused("predict --force onto a folder" "pics_profiles.png is a folder" ${predict} --plots ${WORKDIR}/pics --force)
file(WRITE ${WORKDIR}/not-a-picture.png "not a picture")
file(READ ${WORKDIR}/theirs.h5 content)
if(NOT content STREQUAL "someone else's file" OR NOT IS_DIRECTORY ${WORKDIR}/pics_profiles.png)
  message(FATAL_ERROR "a refused --force changed what it refused to replace")
endif()

set(phase phase --x-points 2 --y-points 2)
expect_ok("phase" ${phase} --out ${WORKDIR}/phase.png --csv ${WORKDIR}/phase.csv)
expect_refused("phase onto its earlier picture" "phase.png exists" ${phase} --out ${WORKDIR}/phase.png)
expect_ok("phase --force onto its earlier picture and grid" ${phase} --out ${WORKDIR}/phase.png --csv ${WORKDIR}/phase.csv --force)
expect_refused("phase --force onto another program's CSV" "theirs.csv exists and was not written by tumbler" ${phase} --out ${WORKDIR}/phase.png --csv ${WORKDIR}/theirs.csv --force)
expect_refused("phase --force onto another program's picture" "theirs.png exists and was not written by tumbler" ${phase} --out ${WORKDIR}/theirs.png --force)
expect_refused("phase --force onto a file that is not a picture" "not-a-picture.png exists and was not written by tumbler" ${phase} --out ${WORKDIR}/not-a-picture.png --force)

file(MAKE_DIRECTORY ${WORKDIR}/runs)
expect_ok("verify agreement --csv" verify agreement --runs ${WORKDIR}/runs --csv ${WORKDIR}/agreement.csv)
expect_refused("verify agreement onto its earlier table" "agreement.csv exists" verify agreement --runs ${WORKDIR}/runs --csv ${WORKDIR}/agreement.csv)
expect_ok("verify agreement --force onto its earlier table" verify agreement --runs ${WORKDIR}/runs --csv ${WORKDIR}/agreement.csv --force)
expect_refused("verify agreement --force onto another program's CSV" "theirs.csv exists and was not written by tumbler" verify agreement --runs ${WORKDIR}/runs --csv ${WORKDIR}/theirs.csv --force)
file(REMOVE_RECURSE ${WORKDIR})
