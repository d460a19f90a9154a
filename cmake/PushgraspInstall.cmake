# What `cmake --install` puts under the prefix besides the targets (which pushgrasp_add_library,
# pushgrasp_add_module and apps/ install): the scenarios, the faults, the robot profiles and the teach-in data, the licences, and
# the CMake package for find_package(pushgrasp CONFIG).
include(CMakePackageConfigHelpers)

# Data, with the source tree's relative layout: the vpg scenario names its test case as
# ../../data/real/vpg/..., so that capture (72 KB, with its licence) goes along.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/scenarios
  DESTINATION ${PUSHGRASP_INSTALL_DATADIR}/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/faults
  DESTINATION ${PUSHGRASP_INSTALL_DATADIR}/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/robots
  DESTINATION ${PUSHGRASP_INSTALL_DATADIR}/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/teach_in DESTINATION ${PUSHGRASP_INSTALL_DATADIR}/data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/real/vpg
  DESTINATION ${PUSHGRASP_INSTALL_DATADIR}/data/real)

# Licences: ours, and those of the vendored captures (data/real/SOURCES.md says what came from
# where) in the same folders as in the source tree.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/data/real/SOURCES.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/real)
file(GLOB capture_licences RELATIVE ${PROJECT_SOURCE_DIR}/data/real CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/data/real/*/LICENSE*)
foreach(licence IN LISTS capture_licences)
  get_filename_component(folder ${licence} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/data/real/${licence}
    DESTINATION ${CMAKE_INSTALL_DOCDIR}/data/real/${folder})
endforeach()
# three.js, compiled into libpushgrasp_viz and inlined into every replay page (viz/CMakeLists.txt).
install(FILES ${PROJECT_SOURCE_DIR}/third_party/three/LICENSE ${PROJECT_SOURCE_DIR}/third_party/three/VERSION
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/third_party/three)

# The CMake package: pushgrasp::core, io, reference, viz, robot, eval (and sim), their
# dependencies found again by pushgrasp-config.cmake. 0.x: only the same minor version is
# compatible.
install(EXPORT pushgrasp-targets NAMESPACE pushgrasp:: DESTINATION ${PUSHGRASP_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/pushgrasp-config.cmake.in
  ${PROJECT_BINARY_DIR}/pushgrasp-config.cmake INSTALL_DESTINATION ${PUSHGRASP_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pushgrasp-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pushgrasp-config.cmake
  ${PROJECT_BINARY_DIR}/pushgrasp-config-version.cmake
  ${CMAKE_CURRENT_LIST_DIR}/PushgraspMujoco.cmake DESTINATION ${PUSHGRASP_INSTALL_CMAKEDIR})
