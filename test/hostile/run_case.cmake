# Runs one hostile-input case: the program must end by itself (no signal, no hang)
# with the expected exit status, and its output must name the input.
#   cmake -DCOMMAND="prog;arg;..." -DEXPECT_RC=N -DEXPECT_MESSAGE=regex
#         [-DSETUP="script;arg;..."] [-DTIMEOUT=s] -P run_case.cmake
if(NOT DEFINED TIMEOUT)
  set(TIMEOUT 120)
endif()
if(DEFINED SETUP AND NOT SETUP STREQUAL "")
  execute_process(COMMAND ${SETUP} RESULT_VARIABLE setup_rc)
  if(NOT setup_rc EQUAL 0)
    message(FATAL_ERROR "setup failed (${setup_rc}): ${SETUP}")
  endif()
endif()
execute_process(COMMAND ${COMMAND}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${TIMEOUT})
set(all "${out}${err}")
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "ended by '${rc}' (a signal or the ${TIMEOUT} s limit), not an "
                      "exit status: ${COMMAND}\n${all}")
endif()
if(NOT rc EQUAL EXPECT_RC)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}: ${COMMAND}\n${all}")
endif()
if(NOT all MATCHES "${EXPECT_MESSAGE}")
  message(FATAL_ERROR "output does not match '${EXPECT_MESSAGE}': ${COMMAND}\n${all}")
endif()
message(STATUS "exit ${rc}, output matches '${EXPECT_MESSAGE}'")
