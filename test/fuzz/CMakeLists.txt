# libFuzzer targets for every parser of files and messages, clang only. A fuzzing
# build adds -fsanitize=address,undefined -fsanitize=fuzzer-no-link to
# CMAKE_CXX_FLAGS so the libraries are instrumented; the targets add the fuzzer's main.
# `ppi_fuzz` builds them all; run_fuzz.sh BUILD_DIR SECONDS fuzzes each for SECONDS
# on a copy of its corpus, and the ctest fuzz.corpus replays every corpus once.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES Clang)
  return()
endif()

set(PPI_FUZZ_NAMES "")
# ppi_add_fuzz(<name> LIBS <targets...>): fuzz_<name>.cpp, corpus/<name>/.
function(ppi_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  # The private headers of the io library (native_csv.h, ros_conversions.h).
  target_include_directories(fuzz_${name} PRIVATE
    ${PROJECT_SOURCE_DIR}/src/io ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${PPI_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(PPI_FUZZ_NAMES ${PPI_FUZZ_NAMES} ${name} PARENT_SCOPE)
endfunction()

ppi_add_fuzz(pcd LIBS pcl_penalty_icp::io)
ppi_add_fuzz(kitti_bin LIBS pcl_penalty_icp::io)
ppi_add_fuzz(oxts LIBS pcl_penalty_icp::io)
ppi_add_fuzz(native_csv LIBS pcl_penalty_icp::io)
ppi_add_fuzz(native_manifest LIBS pcl_penalty_icp::io)
ppi_add_fuzz(penalty_file LIBS pcl_penalty_icp::io pcl_penalty_icp::pcl_penalty_icp)
if(TARGET pcl_penalty_icp_mapper)
  ppi_add_fuzz(mapper_config LIBS pcl_penalty_icp::mapper)
endif()
if(PPI_HAS_ROSBAG)
  ppi_add_fuzz(ros_conversions LIBS pcl_penalty_icp::io)
  target_include_directories(fuzz_ros_conversions SYSTEM PRIVATE
    ${PPI_ROSBAG_INCLUDE_DIRS})
  target_link_libraries(fuzz_ros_conversions PRIVATE ${PPI_ROSBAG_LIBRARIES})
  ppi_add_fuzz(ros_wire LIBS pcl_penalty_icp::io)
  target_include_directories(fuzz_ros_wire SYSTEM PRIVATE ${PPI_ROSBAG_INCLUDE_DIRS})
  target_link_libraries(fuzz_ros_wire PRIVATE ${PPI_ROSBAG_LIBRARIES})
endif()

set(targets "")
foreach(name ${PPI_FUZZ_NAMES})
  list(APPEND targets fuzz_${name})
  # Replays the committed corpus (seeds and regression inputs) once: no fuzzing.
  add_test(NAME fuzz.corpus.${name}
    COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.corpus.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
add_custom_target(ppi_fuzz DEPENDS ${targets})
