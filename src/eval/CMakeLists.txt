# pcl_penalty_icp::eval — trajectory and map metrics. Uses PCL, Eigen and io's file
# types only: it judges outputs (of this mapper or of another tool), so nothing of
# the mapper or the simulator.
add_library(pcl_penalty_icp_eval
  trajectory_metrics.cpp
  map_metrics.cpp
)
add_library(pcl_penalty_icp::eval ALIAS pcl_penalty_icp_eval)
target_include_directories(pcl_penalty_icp_eval PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp_eval
  PUBLIC pcl_penalty_icp_io pcl_common pcl_kdtree Eigen3::Eigen
  PRIVATE pcl_io)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_penalty_icp_eval PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(pcl_penalty_icp_eval PRIVATE ${PPI_WARNINGS})
target_compile_features(pcl_penalty_icp_eval PUBLIC cxx_std_17)
set_target_properties(pcl_penalty_icp_eval PROPERTIES EXPORT_NAME eval)
install(TARGETS pcl_penalty_icp_eval EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
