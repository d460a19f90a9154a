pushgrasp_add_library(sim
  SOURCES
    src/mesh.cc
    src/world.cc
    src/scenario.cc
    src/vpg.cc
    src/simulation.cc
    src/renderer.cc
    src/camera_model.cc
    src/sim_camera.cc
    src/robot_model.cc
    src/mujoco_kinematics.cc
    src/grasp_samples.cc
    src/sim_robot.cc
    src/skill_trial.cc
    src/grasp_survey.cc
    src/stone_watch.cc
  PUBLIC_DEPS pushgrasp::core pushgrasp::robot
  PRIVATE_DEPS mujoco::mujoco pushgrasp_osmesa yaml-cpp)
target_compile_definitions(pushgrasp_sim PRIVATE
  PUSHGRASP_REAL_DATA_DIR="${PUSHGRASP_REAL_DATA_DIR}")
