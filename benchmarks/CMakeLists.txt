# Benchmark executables: each prints a table and writes CSV (see README).
get_filename_component(PPI_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_executable(bench_registration bench_registration.cpp)
target_link_libraries(bench_registration PRIVATE pcl_penalty_icp::pcl_penalty_icp pcl_penalty_icp::io pcl_io pcl_filters pcl_features)
target_compile_options(bench_registration PRIVATE ${PPI_WARNINGS})
target_compile_definitions(bench_registration PRIVATE PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}")

# bench_simulator: generation time and size of the simulated datasets (mini, lake/5).
add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE pcl_penalty_icp::sim)
if(OpenMP_CXX_FOUND)
  target_link_libraries(bench_simulator PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(bench_simulator PRIVATE ${PPI_WARNINGS})
