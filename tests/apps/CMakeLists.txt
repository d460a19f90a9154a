pushgrasp_add_test(detect_test SOURCES detect_test.cc DEPS pushgrasp::testing pushgrasp::io
  nlohmann_json::nlohmann_json)
target_compile_definitions(detect_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(detect_test pushgrasp)
pushgrasp_add_test(config_cli_test SOURCES config_test.cc DEPS pushgrasp::testing)
target_compile_definitions(config_cli_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(config_cli_test pushgrasp)
if(PUSHGRASP_BUILD_SIM)
  # The pile eval test runs ten trials (about 3 minutes alone, more beside other tests).
  pushgrasp_add_test(run_test SOURCES run_test.cc DEPS pushgrasp::testing nlohmann_json::nlohmann_json
                     TIMEOUT 900)
  target_compile_definitions(run_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
  add_dependencies(run_test pushgrasp)
  pushgrasp_add_test(bench_test SOURCES bench_test.cc DEPS pushgrasp::testing nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
  add_dependencies(bench_test pushgrasp)
  pushgrasp_add_test(sim_skill_test SOURCES sim_skill_test.cc DEPS pushgrasp::testing)
  target_compile_definitions(sim_skill_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
  add_dependencies(sim_skill_test pushgrasp)
endif()
if(PUSHGRASP_BUILD_SIM)
  # pushgrasp eval: a fake trial command (crashes, hangs, fails on given seeds) and the tests.
  add_executable(fake_trial fake_trial.cc)
  pushgrasp_target_defaults(fake_trial)
  pushgrasp_add_test(eval_test SOURCES eval_test.cc DEPS pushgrasp::testing pushgrasp::eval)
  target_compile_definitions(eval_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>"
    PUSHGRASP_FAKE_TRIAL="$<TARGET_FILE:fake_trial>")
  add_dependencies(eval_test pushgrasp fake_trial)
endif()
pushgrasp_add_test(view_test SOURCES view_test.cc DEPS pushgrasp::testing pushgrasp::io pushgrasp::eval
  nlohmann_json::nlohmann_json)
target_compile_definitions(view_test PRIVATE PUSHGRASP_CLI="$<TARGET_FILE:pushgrasp>")
add_dependencies(view_test pushgrasp)
