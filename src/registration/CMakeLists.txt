# pcl_penalty_icp — the registration library, the part a PCL user takes alone: PCL,
# Eigen and FLANN, nothing else of this project.
add_library(pcl_penalty_icp
  penalty.cpp
  robust_kernel.cpp
  weighting.cpp
  normal_equations.cpp
  pose_covariance.cpp
  flann_kd_tree.cpp
  target_gaussians.cpp
  transformation_estimation_point_to_gaussian.cpp
  penalty_icp.cpp)
add_library(pcl_penalty_icp::pcl_penalty_icp ALIAS pcl_penalty_icp)
target_include_directories(pcl_penalty_icp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp PUBLIC
  pcl_common pcl_kdtree pcl_search pcl_features pcl_registration Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_penalty_icp PUBLIC OpenMP::OpenMP_CXX)
endif()
# flann_kd_tree.cpp instantiates a FLANN index, whose (unused) save/load code calls
# LZ4; Debian's libflann_cpp does not carry that dependency.
find_library(PPI_LZ4_LIBRARY NAMES lz4 REQUIRED)
target_link_libraries(pcl_penalty_icp PRIVATE ${PPI_LZ4_LIBRARY})
target_compile_options(pcl_penalty_icp PRIVATE ${PPI_WARNINGS})
target_compile_features(pcl_penalty_icp PUBLIC cxx_std_17)
set_target_properties(pcl_penalty_icp PROPERTIES EXPORT_NAME pcl_penalty_icp)
install(TARGETS pcl_penalty_icp EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
