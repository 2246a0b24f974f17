# Benchmark executables: each prints a table and writes CSV (see README).
get_filename_component(PPI_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_executable(bench_registration bench_registration.cpp)
target_link_libraries(bench_registration PRIVATE pcl_penalty_icp::pcl_penalty_icp pcl_penalty_icp::io
  pcl_penalty_icp::app pcl_io pcl_filters pcl_features)
target_compile_options(bench_registration PRIVATE ${PPI_WARNINGS})
target_compile_definitions(bench_registration PRIVATE PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}")

# bench_simulator: generation time and size of the simulated datasets (mini, lake/5).
add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE pcl_penalty_icp::sim)
if(OpenMP_CXX_FOUND)
  target_link_libraries(bench_simulator PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(bench_simulator PRIVATE ${PPI_WARNINGS})

# ---------------------------------------------------------------------------
# Evaluation benchmarks.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  # micro_benchmarks: Google Benchmark timings of the registration hot paths.
  add_executable(micro_benchmarks micro_benchmarks.cpp)
  target_link_libraries(micro_benchmarks PRIVATE pcl_penalty_icp::pcl_penalty_icp pcl_io
    pcl_filters benchmark::benchmark)
  target_compile_options(micro_benchmarks PRIVATE ${PPI_WARNINGS})
  target_compile_definitions(micro_benchmarks PRIVATE PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}")
  # micro_benchmarks_mapper: cut-map extraction and epsilon insertion of the mapper.
  if(TARGET pcl_penalty_icp_mapper)
    add_executable(micro_benchmarks_mapper micro_benchmarks_mapper.cpp)
    target_link_libraries(micro_benchmarks_mapper PRIVATE pcl_penalty_icp::mapper
      benchmark::benchmark)
    target_compile_options(micro_benchmarks_mapper PRIVATE ${PPI_WARNINGS})
  endif()
else()
  message(STATUS "pcl_penalty_icp: Google Benchmark not found, no micro_benchmarks")
endif()

# bench_paper: the paper's comparison as a table (simulate -> map -> eval).
if(TARGET pcl_penalty_icp_mapper AND TARGET pcl_penalty_icp_eval AND TARGET pcl_penalty_icp_sim)
  find_package(yaml-cpp REQUIRED) # whether --config sets map.epsilon
  add_executable(bench_paper bench_paper.cpp)
  target_link_libraries(bench_paper PRIVATE pcl_penalty_icp::mapper pcl_penalty_icp::app
    pcl_penalty_icp::eval pcl_penalty_icp::sim yaml-cpp)
  target_compile_options(bench_paper PRIVATE ${PPI_WARNINGS})
endif()

# bench_basin: robustness basin of every method (outdoor pair + simulated forest pairs).
if(TARGET pcl_penalty_icp_sim)
  add_executable(bench_basin bench_basin.cpp basin_methods.cpp)
  # GCC 12 false positive inside PCL's NormalDistributionsTransform (Eigen's JacobiSVD).
  set_source_files_properties(basin_methods.cpp PROPERTIES
    COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_libraries(bench_basin PRIVATE pcl_penalty_icp::pcl_penalty_icp
    pcl_penalty_icp::io pcl_penalty_icp::sim pcl_io pcl_filters pcl_features pcl_registration)
  target_compile_options(bench_basin PRIVATE ${PPI_WARNINGS})
  target_compile_definitions(bench_basin PRIVATE PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}")
  find_package(Open3D QUIET)
  if(NOT Open3D_FOUND)
    message(STATUS "pcl_penalty_icp: Open3D not found, bench_basin has no Open3D peers")
  endif()
endif()

# bench_mapper: time per scan with/without the cut map, map size, bytes per point (lake).
if(TARGET pcl_penalty_icp_mapper AND TARGET pcl_penalty_icp_sim)
  add_executable(bench_mapper bench_mapper.cpp)
  target_link_libraries(bench_mapper PRIVATE pcl_penalty_icp::mapper pcl_penalty_icp::app
    pcl_penalty_icp::sim)
  target_compile_options(bench_mapper PRIVATE ${PPI_WARNINGS})
endif()

# bench_real: the mapper on the shared real sequences (streams generated from the
# nuScenes ground truth, KITTI-360 crispness).
find_package(CLI11 CONFIG QUIET)
if(TARGET pcl_penalty_icp_mapper AND TARGET pcl_penalty_icp_eval AND TARGET pcl_penalty_icp_sim
   AND TARGET CLI11::CLI11)
  add_executable(bench_real bench_real.cpp stacked_scans.cpp)
  target_link_libraries(bench_real PRIVATE pcl_penalty_icp::mapper pcl_penalty_icp::eval
    pcl_penalty_icp::app pcl_penalty_icp::sim CLI11::CLI11)
  target_compile_options(bench_real PRIVATE ${PPI_WARNINGS})
  target_compile_definitions(bench_real PRIVATE PPI_SHARED_DATA_DIR="${PPI_SHARED_DATA_DIR}")
endif()
