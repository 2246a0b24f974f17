# pcl_penalty_icp::io — frame record, dataset readers and writers, ENU conversion.
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(pcl_penalty_icp_io
  dataset.cpp
  scan_file_dataset.cpp
  frame_sync.cpp
  atomic_file.cpp
  text_table.cpp
  csv_table.cpp
  trajectory_io.cpp
  trajectory_plane.cpp
  cloud_io.cpp
  pcd_check.cpp
  pcd_body.cpp
  pcd_blob.cpp
  penalty_file.cpp
  gnss_status.cpp
  enu.cpp
  kitti_bin.cpp
  kitti_raw_format.cpp
  scan_files.cpp
  kitti_raw_dataset.cpp
  scan_folder_dataset.cpp
  rosbag_detect.cpp
  open_dataset.cpp
  native_dataset_writer.cpp
  native_dataset_reader.cpp
  native_csv.cpp
)
add_library(pcl_penalty_icp::io ALIAS pcl_penalty_icp_io)

# The ROS 1 bag reader, only when Debian's librosbag and sensor_msgs are found.
set(PPI_HAS_ROSBAG OFF CACHE INTERNAL "")
if(PCL_PENALTY_ICP_WITH_ROSBAG)
  find_package(rosbag QUIET)
  find_package(sensor_msgs QUIET)
  if(rosbag_FOUND AND sensor_msgs_FOUND)
    message(STATUS "pcl_penalty_icp: ROS bag reader enabled (librosbag found)")
    target_sources(pcl_penalty_icp_io PRIVATE rosbag_dataset.cpp ros_conversions.cpp
      ros_wire.cpp)
    target_include_directories(pcl_penalty_icp_io SYSTEM PRIVATE
      ${rosbag_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
    target_link_libraries(pcl_penalty_icp_io PRIVATE
      ${rosbag_LIBRARIES} ${sensor_msgs_LIBRARIES})
    target_compile_definitions(pcl_penalty_icp_io PRIVATE PCL_PENALTY_ICP_HAS_ROSBAG)
    # For the bag round-trip test, which writes its bag with the same library.
    set(PPI_HAS_ROSBAG ON CACHE INTERNAL "")
    set(PPI_ROSBAG_INCLUDE_DIRS ${rosbag_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
      CACHE INTERNAL "")
    set(PPI_ROSBAG_LIBRARIES ${rosbag_LIBRARIES} ${sensor_msgs_LIBRARIES} CACHE INTERNAL "")
  else()
    message(STATUS "pcl_penalty_icp: librosbag not found, no ROS bag reader")
  endif()
endif()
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
