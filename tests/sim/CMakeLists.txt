# tests of sim
foreach(name mesh world scenario vpg simulation renderer camera_model sim_camera grasp_samples
    stone_watch faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    pushgrasp_add_test(sim_${name}_test SOURCES ${name}_test.cc DEPS pushgrasp::sim)
  endif()
endforeach()

# `pushgrasp sim render` end to end (apps/sim.cc), kept here beside the other sim tests.
pushgrasp_add_test(sim_cli_test SOURCES sim_cli_test.cc DEPS pushgrasp::sim pushgrasp::io)
target_compile_definitions(sim_cli_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(sim_cli_test pushgrasp)

# The robot (issue 4): model, kinematics, simulated interfaces, skills in the simulated world.
foreach(name robot_model mujoco_kinematics sim_robot skill_trial grasp_survey robot_profile)
  pushgrasp_add_test(sim_${name}_test SOURCES ${name}_test.cc DEPS pushgrasp::sim mujoco::mujoco)
endforeach()
