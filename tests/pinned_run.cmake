# One pinned run: `magbeads run SCENE --threads THREADS` into OUTDIR, then the SHA-256 of its
# observables.csv and snapshots/final.xyz against EXPECTED (sha256sum format, one file per
# scene and instruction set, tests/data/pinned/<isa>/<scene>.sha256).  A change that moves
# any bit of a run fails here; one that is meant to regenerates the file with
#   cmake -DBIN=... -DSCENE=... -DOUTDIR=... -DEXPECTED=... -DTHREADS=1 -DUPDATE=ON -P tests/pinned_run.cmake
# (or `bash tools/pin_hashes.sh BUILD_DIR`) and says why in its commit.
foreach(v BIN SCENE OUTDIR EXPECTED THREADS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "pinned_run.cmake: -D${v}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUTDIR}")
execute_process(COMMAND "${BIN}" run "${SCENE}" -o "${OUTDIR}" --threads ${THREADS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "magbeads run ${SCENE} exited ${rc}:\n${out}\n${err}")
endif()

set(got "")
foreach(f observables.csv snapshots/final.xyz)
  file(SHA256 "${OUTDIR}/${f}" h)
  string(APPEND got "${h}  ${f}\n")
endforeach()

if(UPDATE)
  get_filename_component(dir "${EXPECTED}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(WRITE "${EXPECTED}" "${got}")
  message(STATUS "wrote ${EXPECTED}")
  return()
endif()
if(NOT EXISTS "${EXPECTED}")
  # No hashes are pinned for this instruction set: reported as skipped (SKIP_REGULAR_EXPRESSION).
  message(STATUS "MAGBEADS_PIN_SKIPPED: no pinned hashes at ${EXPECTED}")
  return()
endif()
file(READ "${EXPECTED}" want)
if(NOT got STREQUAL want)
  message(FATAL_ERROR "the outputs of ${SCENE} (${THREADS} threads) moved:\n"
                      "expected (${EXPECTED}):\n${want}got:\n${got}"
                      "If the change is meant to move them, regenerate with tools/pin_hashes.sh and "
                      "say why in the commit.")
endif()
message(STATUS "pinned hashes hold: ${SCENE}, ${THREADS} threads")
