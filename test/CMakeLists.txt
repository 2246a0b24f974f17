find_package(GTest REQUIRED)
include(GoogleTest)

# Tests read the shared real data through ../shared/data from the project root.
get_filename_component(PPI_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# ppi_add_test(<name> <source> [WHOLE] LIBS <targets...>)
# WHOLE: one ctest for the whole binary instead of one per test case, for suites whose
# shared fixture is expensive (it would otherwise be set up once per test case).
function(ppi_add_test name source)
  cmake_parse_arguments(ARG "WHOLE" "" "LIBS" ${ARGN})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    message(WARNING "test ${name}: ${source} not found, not built")
    return()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${PPI_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}"
    PPI_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PPI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1800)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endfunction()

foreach(module registration io sim mapper eval app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# libFuzzer targets, when the compiler is clang.
add_subdirectory(fuzz)

# The hostile-input suite runs the example programs.
if(PCL_PENALTY_ICP_BUILD_EXAMPLES AND TARGET penalty_mapper AND TARGET penalty_icp_pair)
  add_subdirectory(hostile)
endif()
