pushgrasp_add_test(draw_test SOURCES draw_test.cc DEPS pushgrasp::viz)
pushgrasp_add_test(overview_test SOURCES overview_test.cc DEPS pushgrasp::viz pushgrasp::testing)
