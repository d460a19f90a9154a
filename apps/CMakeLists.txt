add_executable(pushgrasp main.cc commands.cc config.cc detect.cc)
target_link_libraries(pushgrasp PRIVATE pushgrasp::core pushgrasp::io pushgrasp::reference
  pushgrasp::viz CLI11::CLI11 nlohmann_json::nlohmann_json)
pushgrasp_target_defaults(pushgrasp)
if(PUSHGRASP_BUILD_SIM)
  target_sources(pushgrasp PRIVATE sim.cc run.cc)
  target_sources(pushgrasp PRIVATE sim_skill.cc eval.cc)
  target_link_libraries(pushgrasp PRIVATE pushgrasp::sim pushgrasp::robot pushgrasp::eval)
  # eval states the source tree's commit in its report.
  set_source_files_properties(eval.cc PROPERTIES COMPILE_DEFINITIONS
    "PUSHGRASP_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
  target_compile_definitions(pushgrasp PRIVATE PUSHGRASP_WITH_SIM)
  # bench replaces the global operator new/delete (malloc/free) to count allocations.
  target_sources(pushgrasp PRIVATE bench.cc)
  target_link_libraries(pushgrasp PRIVATE pushgrasp::testing)
  set_source_files_properties(bench.cc PROPERTIES COMPILE_OPTIONS
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>")
endif()
