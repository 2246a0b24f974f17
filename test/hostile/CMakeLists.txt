# The hostile-input suite: each case runs a program on bad input (files, flags,
# configs, output folders) and asserts its exit status and that its message names
# the input; a signal or a hang fails the case. Inputs are made by make_inputs.sh
# into the build tree.
set(PPI_HOSTILE_DIR ${CMAKE_CURRENT_BINARY_DIR}/inputs)
set(PPI_HOSTILE_MAKE ${CMAKE_CURRENT_SOURCE_DIR}/make_inputs.sh)

# ppi_hostile_case(<name> RC <status> MESSAGE <regex> COMMAND <program> <args...>)
# Program arguments may use @IN@ for the inputs folder and @OUT@ for a fresh scratch
# folder of this case.
function(ppi_hostile_case name)
  cmake_parse_arguments(ARG "" "RC;MESSAGE;TIMEOUT" "COMMAND" ${ARGN})
  if(NOT DEFINED ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/out/${name})
  string(REPLACE "@IN@" "${PPI_HOSTILE_DIR}" cmd "${ARG_COMMAND}")
  string(REPLACE "@OUT@" "${scratch}" cmd "${cmd}")
  add_test(NAME hostile.${name}
    COMMAND ${CMAKE_COMMAND}
      "-DCOMMAND=${cmd}" -DEXPECT_RC=${ARG_RC} "-DEXPECT_MESSAGE=${ARG_MESSAGE}"
      -DTIMEOUT=${ARG_TIMEOUT} "-DSCRATCH=${scratch}"
      "-DSETUP=bash;${PPI_HOSTILE_MAKE};${PPI_HOSTILE_DIR};${scratch};${PPI_SHARED_DATA_DIR}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(hostile.${name} PROPERTIES TIMEOUT 300 LABELS hostile)
endfunction()

# One file of cases per class of input.
include(${CMAKE_CURRENT_SOURCE_DIR}/cases_files.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cases_cli.cmake)

# make_inputs.sh deletes what it is given: it must refuse folders not its own.
add_test(NAME hostile.make_inputs_refuses_foreign_folders
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/refuses_foreign_folders.sh ${PPI_HOSTILE_MAKE})
set_tests_properties(hostile.make_inputs_refuses_foreign_folders PROPERTIES
  TIMEOUT 60 LABELS hostile)
