# pcl_penalty_icp::mapper — prior, map index, cut map, Mapper and runMapper.
find_package(yaml-cpp REQUIRED)

add_library(pcl_penalty_icp_mapper
  mapper_config.cpp
  mapper_config_yaml.cpp
  prior.cpp
  heading_offset.cpp
  pose_filter.cpp
  accel_noise_estimator.cpp
  drift_smoother.cpp
  mahalanobis_gate.cpp
  map_alignment.cpp
  map_anchor.cpp
  scan_filter.cpp
  voxel_hash_map.cpp
  target_point.cpp
  target_tiles.cpp
  change_counts.cpp
  gaussian_refresh.cpp
  local_map.cpp
  cut_map_tree.cpp
  cut_map.cpp
  target_grid.cpp
  incremental_cut_map.cpp
  deskew.cpp
  mapper_deskew.cpp
  scan_stack.cpp
  mapper.cpp
  mapper_enu_outputs.cpp
  mapper_outputs.cpp
  output_folder.cpp
  run_mapper.cpp
  sanity_checks.cpp
)
add_library(pcl_penalty_icp::mapper ALIAS pcl_penalty_icp_mapper)
target_include_directories(pcl_penalty_icp_mapper PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp_mapper
  PUBLIC pcl_penalty_icp pcl_penalty_icp_io pcl_common pcl_search pcl_filters Eigen3::Eigen
  PRIVATE yaml-cpp)
target_compile_options(pcl_penalty_icp_mapper PRIVATE ${PPI_WARNINGS})
set_target_properties(pcl_penalty_icp_mapper PROPERTIES EXPORT_NAME mapper)
install(TARGETS pcl_penalty_icp_mapper EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
