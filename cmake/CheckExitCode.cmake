# Bad input exits with code 2 and one "rubble: error:" line (README, "Exit codes"); run by ctest.
foreach(args "version;--kokkos-threads=0" "run;${CMAKE_CURRENT_LIST_DIR}/../configs" "run;--set;run.t_end_s=inf"
             "study;${CMAKE_CURRENT_LIST_DIR}/../configs/studies/tiny.toml;--dir;${CMAKE_CURRENT_LIST_DIR}/../README.md/x"
             "shape;--density;nan" "run;--no-such-flag")
  execute_process(COMMAND ${RUBBLE} ${args} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "rubble ${args}: exit code ${rc}, expected 2; stderr: ${err}")
  endif()
  if(NOT err MATCHES "rubble: error: |accepted: |required|not expected|following argument")
    message(FATAL_ERROR "rubble ${args}: no 'rubble: error:' line; stderr: ${err}")
  endif()
endforeach()
