# pcl_penalty_icp::io — frame record, dataset readers and writers, ENU conversion.
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
set(PPI_NEEDS_GEOGRAPHICLIB ON CACHE INTERNAL "")
set(PPI_NEEDS_YAMLCPP ON CACHE INTERNAL "")

add_library(pcl_penalty_icp_io
  frame_sync.cpp
  atomic_file.cpp
  text_table.cpp
  trajectory_io.cpp
  cloud_io.cpp
  gnss_status.cpp
  enu.cpp
  kitti_bin.cpp
  kitti_raw_format.cpp
  scan_files.cpp
  kitti_raw_dataset.cpp
  scan_folder_dataset.cpp
  native_dataset_writer.cpp
  native_dataset_reader.cpp
)
add_library(pcl_penalty_icp::io ALIAS pcl_penalty_icp_io)
target_include_directories(pcl_penalty_icp_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcl_penalty_icp_io
  PUBLIC pcl_common pcl_io Eigen3::Eigen
  PRIVATE ${GeographicLib_LIBRARIES} yaml-cpp)
target_include_directories(pcl_penalty_icp_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_compile_options(pcl_penalty_icp_io PRIVATE ${PPI_WARNINGS})
set_target_properties(pcl_penalty_icp_io PROPERTIES EXPORT_NAME io)
install(TARGETS pcl_penalty_icp_io EXPORT pcl_penalty_icpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
