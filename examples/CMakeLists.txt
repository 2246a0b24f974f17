# Example programs: they use the libraries and hold no algorithm of their own.
add_executable(penalty_icp_pair penalty_icp_pair.cpp)
target_link_libraries(penalty_icp_pair PRIVATE pcl_penalty_icp::pcl_penalty_icp pcl_penalty_icp::io
  pcl_penalty_icp::app pcl_io pcl_filters)
target_compile_options(penalty_icp_pair PRIVATE ${PPI_WARNINGS})
install(TARGETS penalty_icp_pair RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# simulate_forest: writes the simulated subarctic forest dataset (pcl_penalty_icp::sim).
find_package(CLI11 CONFIG QUIET)
add_executable(simulate_forest simulate_forest.cpp)
target_link_libraries(simulate_forest PRIVATE pcl_penalty_icp::sim pcl_penalty_icp::app)
if(TARGET CLI11::CLI11)
  target_link_libraries(simulate_forest PRIVATE CLI11::CLI11)
endif()
target_compile_options(simulate_forest PRIVATE ${PPI_WARNINGS})
install(TARGETS simulate_forest RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# penalty_mapper: the main job (pcl_penalty_icp::mapper); simulates `mini` without --dataset.
if(TARGET pcl_penalty_icp_mapper AND TARGET pcl_penalty_icp_sim AND TARGET CLI11::CLI11)
  add_executable(penalty_mapper penalty_mapper.cpp)
  target_link_libraries(penalty_mapper PRIVATE pcl_penalty_icp::mapper pcl_penalty_icp::app
    pcl_penalty_icp::sim CLI11::CLI11)
  target_compile_options(penalty_mapper PRIVATE ${PPI_WARNINGS})
  install(TARGETS penalty_mapper RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# streams_from_trajectory: real scans + ground truth -> dataset with generated GNSS/IMU.
if(TARGET pcl_penalty_icp_sim AND TARGET CLI11::CLI11)
  add_executable(streams_from_trajectory streams_from_trajectory.cpp)
  target_link_libraries(streams_from_trajectory PRIVATE pcl_penalty_icp::sim CLI11::CLI11)
  target_compile_options(streams_from_trajectory PRIVATE ${PPI_WARNINGS})
  install(TARGETS streams_from_trajectory RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
