# What `tumbler run` leaves beside its run file. (1) --force removes an earlier run's pictures and
# drift tables, so none can pass for the new run's; without --force they are never overwritten;
# --force replaces nothing this program did not write. (2) A picture that cannot be drawn (gnuplot
# not on PATH) is reported, and the run file still completes: the data are all there.
# Script mode: cmake -DTUMBLER=... -DCASE=... -DWORKDIR=... -P this file.
file(READ ${CASE} text)
string(REGEX REPLACE "duration_s = [0-9.]+" "duration_s = 0.05" text "${text}")
string(REGEX REPLACE "settle_s = [0-9.]+" "settle_s = 0.05" text "${text}")
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
file(WRITE ${WORKDIR}/short.toml "${text}")
string(REPLACE "pictures = true" "pictures = false" quiet_text "${text}")
file(WRITE ${WORKDIR}/no-pictures.toml "${quiet_text}")

# (1) stale side outputs of an earlier run under the same name: the earlier run file is a real
# one (this program's), its pictures and tables are stale stand-ins
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/no-pictures.toml --out ${WORKDIR}/run.h5 --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the earlier run failed:\n${err}")
endif()
foreach(stale run_index.png run_surface.png run_drift.csv run_drift_early.csv)
  file(WRITE ${WORKDIR}/${stale} "from an earlier run")
endforeach()
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/no-pictures.toml --out ${WORKDIR}/run.h5 --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "tumbler run overwrote run.h5 without --force")
endif()
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/no-pictures.toml --out ${WORKDIR}/run.h5 --quiet --force
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tumbler run --force failed:\n${err}")
endif()
foreach(stale run_index.png run_surface.png)
  if(EXISTS ${WORKDIR}/${stale})
    message(FATAL_ERROR "--force left the earlier run's ${stale} beside the new run")
  endif()
endforeach()
foreach(f run_drift.csv run_drift_early.csv)
  if(EXISTS ${WORKDIR}/${f})
    file(READ ${WORKDIR}/${f} content)
    if(content STREQUAL "from an earlier run")
      message(FATAL_ERROR "--force left the earlier run's ${f} beside the new run")
    endif()
  endif()
endforeach()

# (1a) --force replaces only what this program wrote: not another program's file, not a folder,
# not the case file itself; each is named and left as it was
file(WRITE ${WORKDIR}/theirs.h5 "not a tumbler run file")
file(MAKE_DIRECTORY ${WORKDIR}/folder.h5)
foreach(refusal "theirs.h5 exists and was not written by tumbler" "folder.h5 is a folder"
        "no-pictures.toml is an input of this command")
  string(REGEX REPLACE " .*" "" target "${refusal}")
  execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/no-pictures.toml --out ${WORKDIR}/${target} --quiet --force
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${refusal}")
    message(FATAL_ERROR "--force --out ${target} was not refused with '${refusal}':\n${err}")
  endif()
endforeach()
file(READ ${WORKDIR}/theirs.h5 content)
if(NOT content STREQUAL "not a tumbler run file" OR NOT IS_DIRECTORY ${WORKDIR}/folder.h5)
  message(FATAL_ERROR "a refused --force changed what it refused to replace")
endif()
file(READ ${WORKDIR}/no-pictures.toml content)
if(NOT content STREQUAL "${quiet_text}")
  message(FATAL_ERROR "a refused --force changed the case file")
endif()

# (1b) without --force, an earlier run's picture is not overwritten: the run is refused at once
file(WRITE ${WORKDIR}/fresh_index.png "from an earlier run")
execute_process(COMMAND ${TUMBLER} run ${WORKDIR}/no-pictures.toml --out ${WORKDIR}/fresh.h5 --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "fresh_index.png exists .an earlier run's.; refusing to overwrite it")
  message(FATAL_ERROR "a run beside an earlier run's picture was not refused:\n${err}")
endif()
if(EXISTS ${WORKDIR}/fresh.h5.partial OR EXISTS ${WORKDIR}/fresh.h5)
  message(FATAL_ERROR "the refused run left a run file")
endif()

# (2) no gnuplot on PATH
execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=/nonexistent
  ${TUMBLER} run ${WORKDIR}/short.toml --out ${WORKDIR}/nognuplot.h5 --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a run without gnuplot failed:\n${out}\n${err}")
endif()
if(NOT EXISTS ${WORKDIR}/nognuplot.h5 OR EXISTS ${WORKDIR}/nognuplot.h5.partial)
  message(FATAL_ERROR "a run without gnuplot did not complete its run file")
endif()
if(NOT out MATCHES "pictures +NOT DRAWN: cannot draw .*gnuplot could not be started")
  message(FATAL_ERROR "the summary does not say why the pictures are missing:\n${out}")
endif()
file(REMOVE_RECURSE ${WORKDIR})
