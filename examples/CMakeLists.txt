# Example programs: they use the libraries and hold no algorithm of their own.
add_executable(penalty_icp_pair penalty_icp_pair.cpp)
target_link_libraries(penalty_icp_pair PRIVATE pcl_penalty_icp::pcl_penalty_icp pcl_io pcl_filters)
target_compile_options(penalty_icp_pair PRIVATE ${PPI_WARNINGS})
install(TARGETS penalty_icp_pair RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
