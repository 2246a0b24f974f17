cmake_minimum_required(VERSION 3.16)
# VTK (pulled in by PCLConfig) needs the C language for its MPI target.
project(pcl_penalty_icp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PCL_PENALTY_ICP_BUILD_TESTS "Build the GoogleTest suite" OFF)
option(PCL_PENALTY_ICP_BUILD_EXAMPLES "Build the example programs" OFF)
option(PCL_PENALTY_ICP_BUILD_BENCHMARKS "Build the benchmark executables" OFF)
option(PCL_PENALTY_ICP_WITH_ROSBAG "Build the ROS 1 bag reader when librosbag is found" ON)

# GeographicLib ships only a Find module on Debian.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search features filters registration io)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# -Wno-array-bounds: GCC 12 false positive inside Eigen SSE loads instantiated by
# PCL's own TransformationEstimationSVD (pcl::IterativeClosestPoint's default).
set(PPI_WARNINGS -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)

# ---------------------------------------------------------------------------
# Registration library (the part a PCL user takes alone): PCL, Eigen, FLANN.
add_library(pcl_penalty_icp
  src/penalty.cpp
  src/robust_kernel.cpp
  src/normal_equations.cpp
  src/batch_kd_tree.cpp
  src/target_gaussians.cpp
  src/transformation_estimation_point_to_gaussian.cpp
  src/penalty_icp.cpp)
add_library(pcl_penalty_icp::pcl_penalty_icp ALIAS pcl_penalty_icp)
target_include_directories(pcl_penalty_icp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp PUBLIC
  pcl_common pcl_kdtree pcl_search pcl_features pcl_registration Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_penalty_icp PUBLIC OpenMP::OpenMP_CXX)
endif()
# src/batch_kd_tree.cpp instantiates a FLANN index, whose (unused) save/load code
# calls LZ4; Debian's libflann_cpp does not carry that dependency.
find_library(PPI_LZ4_LIBRARY NAMES lz4 REQUIRED)
target_link_libraries(pcl_penalty_icp PRIVATE ${PPI_LZ4_LIBRARY})
target_compile_options(pcl_penalty_icp PRIVATE ${PPI_WARNINGS})
target_compile_features(pcl_penalty_icp PUBLIC cxx_std_17)
set_target_properties(pcl_penalty_icp PROPERTIES EXPORT_NAME pcl_penalty_icp)
set(PPI_EXPORTED_TARGETS pcl_penalty_icp)

# ---------------------------------------------------------------------------
# The other libraries (io, sim, mapper, app, eval) each live in their own folder.
foreach(module io sim mapper app eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

if(PCL_PENALTY_ICP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PCL_PENALTY_ICP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(PCL_PENALTY_ICP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# ---------------------------------------------------------------------------
# Install and export: find_package(pcl_penalty_icp) gives pcl_penalty_icp::<target>.
install(DIRECTORY include/pcl_penalty_icp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${PPI_EXPORTED_TARGETS}
  EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT pcl_penalty_icpTargets
  NAMESPACE pcl_penalty_icp::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
configure_package_config_file(cmake/pcl_penalty_icpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
