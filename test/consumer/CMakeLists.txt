# A tiny downstream project: finds the installed package and replaces
# pcl::IterativeClosestPoint with PenaltyIterativeClosestPoint.
cmake_minimum_required(VERSION 3.16)
project(pcl_penalty_icp_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_penalty_icp 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_penalty_icp::pcl_penalty_icp)
