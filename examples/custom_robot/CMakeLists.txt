# A robot integration that compiles: a stand-in robot behind the robot interfaces (my_robot.h),
# playing the recorded depth frames of frames/, runs the collection loop (main.cc).
add_library(pushgrasp_example_custom_robot STATIC my_robot.cc)
target_include_directories(pushgrasp_example_custom_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pushgrasp_example_custom_robot PUBLIC pushgrasp::robot PRIVATE pushgrasp::io)
pushgrasp_target_defaults(pushgrasp_example_custom_robot)

add_executable(custom_robot main.cc)
target_link_libraries(custom_robot PRIVATE pushgrasp_example_custom_robot)
target_compile_definitions(custom_robot PRIVATE
  CUSTOM_ROBOT_FRAMES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/frames")
pushgrasp_target_defaults(custom_robot)

if(PUSHGRASP_BUILD_TESTS)
  # The example as a user runs it; tests/examples/custom_robot_test.cc checks its behaviour.
  add_test(NAME CustomRobotExample.RunsAsShipped COMMAND custom_robot)
  set_tests_properties(CustomRobotExample.RunsAsShipped PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "decision 0: grasp.*collected.*stop: workspace_empty")
endif()
