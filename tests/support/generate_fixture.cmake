# CTest fixture setup: a fresh generated dataset in OUT (`sotbench generate ARGS --out OUT`).
# Usage: cmake -DBIN=<sotbench> -DOUT=<folder> "-DARGS=--preset;tiny;..." -P generate_fixture.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${BIN} generate ${ARGS} --out ${OUT} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fixture generation failed (${rc}): ${err}")
endif()
