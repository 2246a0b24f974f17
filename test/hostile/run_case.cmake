# Runs one hostile-input case: the program must end by itself (no signal, no hang)
# with the expected exit status, and its output must name the input.
#   cmake -DCOMMAND="prog;arg;..." -DEXPECT_RC=N -DEXPECT_MESSAGE=regex
#         [-DSETUP="script;arg;..."] [-DSCRATCH=folder] [-DTIMEOUT=s] -P run_case.cmake
# SCRATCH (the case's scratch folder) is deleted when the case ends, passed or failed:
# the scenarios simulate datasets (up to 100 MB), and on a machine short of disk the
# leftovers of earlier cases made later ones fail with ENOSPC. Set the environment
# variable PPI_KEEP_SCRATCH=1 to keep it for a look.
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
if(DEFINED SCRATCH AND NOT SCRATCH STREQUAL "" AND NOT "$ENV{PPI_KEEP_SCRATCH}" STREQUAL "1")
  file(REMOVE_RECURSE "${SCRATCH}")
endif()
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
