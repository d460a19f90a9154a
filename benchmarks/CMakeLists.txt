# Google Benchmark suites, over the synthetic scenes and measuring helpers of tests/testing.

add_executable(perception_benchmark perception_benchmark.cc)
target_link_libraries(perception_benchmark PRIVATE pushgrasp::core pushgrasp::reference
  pushgrasp::testing pushgrasp_pcl benchmark::benchmark_main)
pushgrasp_target_defaults(perception_benchmark)
target_include_directories(perception_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/core/src)

# S3 with IK on the simulated robot.
if(PUSHGRASP_BUILD_SIM)
  add_executable(selection_benchmark selection_benchmark.cc)
  target_link_libraries(selection_benchmark PRIVATE pushgrasp::core pushgrasp::robot
    pushgrasp::sim benchmark::benchmark)
  pushgrasp_target_defaults(selection_benchmark)
endif()
