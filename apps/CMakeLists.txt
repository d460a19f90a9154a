add_executable(pushgrasp main.cc commands.cc config.cc detect.cc score.cc view.cc)
target_link_libraries(pushgrasp PRIVATE pushgrasp::core pushgrasp::io pushgrasp::reference
  pushgrasp::viz pushgrasp::eval CLI11::CLI11 nlohmann_json::nlohmann_json)
pushgrasp_target_defaults(pushgrasp)
if(PUSHGRASP_BUILD_SIM)
  target_sources(pushgrasp PRIVATE sim.cc run.cc)
  target_sources(pushgrasp PRIVATE sim_skill.cc eval.cc)
  target_link_libraries(pushgrasp PRIVATE pushgrasp::sim pushgrasp::robot)
  # eval states the source tree's commit in its report when it runs from the build tree, and the
  # version only when installed (the tree may be gone, or moved on).
  set_property(SOURCE eval.cc APPEND PROPERTY COMPILE_DEFINITIONS
    PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PUSHGRASP_BUILD_EXE="$<TARGET_FILE:pushgrasp>"
    PUSHGRASP_VERSION="${PROJECT_VERSION}")
  target_compile_definitions(pushgrasp PRIVATE PUSHGRASP_WITH_SIM)
  # bench counts allocations: the CLI replaces every global operator new/delete, except in
  # sanitizer builds (tests/testing/allocation_counter.h).
  target_sources(pushgrasp PRIVATE bench.cc)
  target_link_libraries(pushgrasp PRIVATE pushgrasp::testing pushgrasp::allocation_counter)
endif()

# Installed in <bindir>, finding the libraries in <libdir> relative to itself.
file(RELATIVE_PATH libdir_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(pushgrasp PROPERTIES INSTALL_RPATH "$ORIGIN/${libdir_from_bindir}")
install(TARGETS pushgrasp)
