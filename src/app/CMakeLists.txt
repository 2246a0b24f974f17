# pcl_penalty_icp::app — the application side of the mapper for the programs
# (penalty_mapper, the benchmarks): progress display, Ctrl-C handling, the OpenMP
# wait policy and the malloc policy; the mapper library itself neither draws nor touches signals.
add_library(pcl_penalty_icp_app
  malloc_policy.cpp
  omp_wait_policy.cpp
  progress_display.cpp
  sigint_stop.cpp
)
add_library(pcl_penalty_icp::app ALIAS pcl_penalty_icp_app)
target_include_directories(pcl_penalty_icp_app PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp_app PUBLIC pcl_penalty_icp_mapper)
target_compile_options(pcl_penalty_icp_app PRIVATE ${PPI_WARNINGS})
set_target_properties(pcl_penalty_icp_app PROPERTIES EXPORT_NAME app)
install(TARGETS pcl_penalty_icp_app EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
