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
option(PCL_PENALTY_ICP_LONG_TESTS "Build the long mapper suites (minutes each)" ON)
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
# The libraries, each in its own folder: registration (PCL, Eigen, FLANN only), io,
# sim (uses io), mapper (uses registration and io), app (the programs' progress
# display and signals), eval (uses io).
foreach(module registration io sim mapper app eval)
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
install(EXPORT pcl_penalty_icpTargets
  NAMESPACE pcl_penalty_icp::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
# The package config looks up an imported target when an exported library names it
# in its link interface: as a PUBLIC dependency, or as a PRIVATE one of a static
# library (the consumer links it too, as $<LINK_ONLY:...>).
set(PPI_CONFIG_NEEDS_OPENMP OFF)
set(PPI_CONFIG_NEEDS_YAMLCPP OFF)
foreach(lib pcl_penalty_icp pcl_penalty_icp_io pcl_penalty_icp_sim pcl_penalty_icp_mapper
            pcl_penalty_icp_eval)
  if(TARGET ${lib})
    get_target_property(deps ${lib} INTERFACE_LINK_LIBRARIES)
    if(deps MATCHES "(^|;|:)OpenMP::OpenMP_CXX(>|;|$)")
      set(PPI_CONFIG_NEEDS_OPENMP ON)
    endif()
    if(deps MATCHES "(^|;|:)yaml-cpp(>|;|$)")
      set(PPI_CONFIG_NEEDS_YAMLCPP ON)
    endif()
  endif()
endforeach()
configure_package_config_file(cmake/pcl_penalty_icpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_penalty_icpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_penalty_icp)
