# pcl_penalty_icp::sim — simulated subarctic forest (world, RS-16 ray caster, GNSS/IMU
# models, presets); writes datasets only through io's NativeDatasetWriter.
add_library(pcl_penalty_icp_sim
  primitives_intersect.cpp
  primitives_distance.cpp
  primitives_bounds.cpp
  terrain.cpp
  route.cpp
  world.cpp
  world_ray_cast.cpp
  world_distance.cpp
  route_field.cpp
  snow_terrain.cpp
  building_placement.cpp
  forest_growth.cpp
  world_generator.cpp
  lidar.cpp
  platform.cpp
  trajectory.cpp
  gnss_model.cpp
  imu_model.cpp
  simulation_config.cpp
  presets.cpp
  simulation.cpp
  simulate_dataset.cpp
  trajectory_streams.cpp
  real_sequence.cpp
  streams_dataset.cpp
)
add_library(pcl_penalty_icp::sim ALIAS pcl_penalty_icp_sim)
target_include_directories(pcl_penalty_icp_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp_sim PUBLIC pcl_penalty_icp::io pcl_common Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_penalty_icp_sim PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(pcl_penalty_icp_sim PRIVATE ${PPI_WARNINGS})
target_compile_features(pcl_penalty_icp_sim PUBLIC cxx_std_17)
set_target_properties(pcl_penalty_icp_sim PROPERTIES EXPORT_NAME sim)
install(TARGETS pcl_penalty_icp_sim EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
