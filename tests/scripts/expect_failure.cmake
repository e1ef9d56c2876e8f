# Runs COMMAND (a ;-list) and passes only when it exits non-zero and its output matches EXPECT:
# a test that a program fails, and fails for the stated reason (WILL_FAIL alone would also pass
# on a crash or a missing file).
# Usage: cmake -DCOMMAND=<prog;args...> -DEXPECT=<regex> -P expect_failure.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "expected a failure, but `${COMMAND}` exited with status 0")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "`${COMMAND}` failed (${rc}) but its output does not match `${EXPECT}`")
endif()
message("failed as expected (exit status ${rc})")
