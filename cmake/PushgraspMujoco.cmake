# mujoco::mujoco: MuJoCo's own CMake package when it has one (Debian's needs OpenGL's headers),
# else an imported target made here from the library and the header. Included by the build
# (PushgraspDependencies.cmake) and by the installed pushgrasp-config.cmake, whose sim target links
# it; sets PUSHGRASP_MUJOCO_FOUND.
if(NOT TARGET mujoco::mujoco)
  find_package(mujoco QUIET CONFIG)
endif()
if(NOT TARGET mujoco::mujoco)
  find_library(MUJOCO_LIBRARY NAMES mujoco)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  if(MUJOCO_LIBRARY AND MUJOCO_INCLUDE_DIR)
    add_library(mujoco::mujoco UNKNOWN IMPORTED)
    set_target_properties(mujoco::mujoco PROPERTIES
      IMPORTED_LOCATION ${MUJOCO_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${MUJOCO_INCLUDE_DIR})
  endif()
endif()
if(TARGET mujoco::mujoco)
  set(PUSHGRASP_MUJOCO_FOUND TRUE)
else()
  set(PUSHGRASP_MUJOCO_FOUND FALSE)
endif()
