# tests of examples/: the stand-in robot of examples/custom_robot and the collection loop over it
pushgrasp_add_test(examples_custom_robot_test SOURCES custom_robot_test.cc
  DEPS pushgrasp_example_custom_robot pushgrasp::io)
target_link_libraries(examples_custom_robot_test PRIVATE yaml-cpp)
