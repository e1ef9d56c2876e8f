# Checks shared by the ctest scripts run with `cmake -P` (tests/hairgen, tests/install).
# A script sets HAIRGEN (the binary) and WORK (its scratch folder) before calling run().

# run(<expected exit code> <hairgen arguments>...): runs hairgen in WORK and fails the test on
# another exit code; LAST_OUT and LAST_ERR hold its output for the checks after it.
function(run expected_rc)
  execute_process(COMMAND ${HAIRGEN} ${ARGN} WORKING_DIRECTORY "${WORK}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "hairgen ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(LAST_OUT "${out}" PARENT_SCOPE)
  set(LAST_ERR "${err}" PARENT_SCOPE)
endfunction()

function(expect_contains text what)
  string(FIND "${text}" "${what}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "expected to find '${what}' in:\n${text}")
  endif()
endfunction()

# The two files have the same bytes.
function(expect_same a b)
  file(SHA256 "${a}" ha)
  file(SHA256 "${b}" hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${a} and ${b} differ")
  endif()
endfunction()
