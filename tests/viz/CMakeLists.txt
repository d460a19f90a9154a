pushgrasp_add_test(draw_test SOURCES draw_test.cc DEPS pushgrasp::viz)
pushgrasp_add_test(overview_test SOURCES overview_test.cc DEPS pushgrasp::viz pushgrasp::testing)
pushgrasp_add_test(plot_test SOURCES plot_test.cc DEPS pushgrasp::viz)
pushgrasp_add_test(replay_test SOURCES replay_test.cc DEPS pushgrasp::viz nlohmann_json::nlohmann_json)

# The replay page in a real browser (ctest -L browser): Debian's chromium driven by playwright-core
# (tests/viz/browser/package.json, installed by scripts/install-deps with `npm ci`; nothing is
# downloaded here). One short run with --view, made once by the fixture, is what every check opens.
if(PUSHGRASP_BUILD_SIM)
  find_program(PUSHGRASP_NODE node)
  set(view_run ${CMAKE_CURRENT_BINARY_DIR}/view_browser_run)
  add_test(NAME view_browser_run
    COMMAND sh -c "rm -rf \"$1\" && exec \"$0\" run --max-actions 2 --quiet --view --out \"$1\""
      $<TARGET_FILE:pushgrasp> ${view_run})
  set_tests_properties(view_browser_run PROPERTIES FIXTURES_SETUP view_browser_run
    LABELS browser TIMEOUT 400)
  if(PUSHGRASP_NODE)
    add_test(NAME view_browser_test
      COMMAND ${PUSHGRASP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_test.mjs
        --cli $<TARGET_FILE:pushgrasp> --run ${view_run}
        --out ${CMAKE_CURRENT_BINARY_DIR}/view_browser_test)
  else()
    add_test(NAME view_browser_test COMMAND sh -c
      "echo 'node not found: scripts/install-deps installs it' >&2; exit 1")
  endif()
  set_tests_properties(view_browser_test PROPERTIES FIXTURES_REQUIRED view_browser_run
    LABELS browser TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
