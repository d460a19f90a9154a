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
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS mujoco::mujoco pushgrasp_osmesa yaml-cpp)
target_compile_definitions(pushgrasp_sim PRIVATE
  PUSHGRASP_REAL_DATA_DIR="${PUSHGRASP_REAL_DATA_DIR}")
