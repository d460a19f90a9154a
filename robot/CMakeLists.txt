pushgrasp_add_library(robot
  SOURCES
    src/interfaces.cc
    src/kinematics.cc
    src/teach_in.cc
    src/skills.cc
    src/collection.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS pushgrasp::io yaml-cpp)
