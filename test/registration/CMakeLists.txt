set(CORE pcl_penalty_icp::pcl_penalty_icp pcl_io pcl_filters)
ppi_add_test(test_penalty test_penalty.cpp LIBS ${CORE})
ppi_add_test(test_robust_kernel test_robust_kernel.cpp LIBS ${CORE})
ppi_add_test(test_target_gaussians test_target_gaussians.cpp LIBS ${CORE})
ppi_add_test(test_transformation_estimation test_transformation_estimation.cpp LIBS ${CORE})
ppi_add_test(test_penalty_icp test_penalty_icp.cpp LIBS ${CORE})
ppi_add_test(test_back_face_rejection test_back_face_rejection.cpp LIBS ${CORE})
ppi_add_test(test_target_search test_target_search.cpp LIBS ${CORE})
ppi_add_test(test_real_pairs test_real_pairs.cpp LIBS ${CORE})
ppi_add_test(test_weighting test_weighting.cpp LIBS ${CORE})

# The installed package works for a downstream project (find_package + link).
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/test/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -P ${PROJECT_SOURCE_DIR}/test/consumer/run_consumer.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900)
ppi_add_test(test_omp_exception test_omp_exception.cpp LIBS ${CORE})
ppi_add_test(test_parallelism test_parallelism.cpp LIBS ${CORE})
