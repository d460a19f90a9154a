pushgrasp_add_test(draw_test SOURCES draw_test.cc DEPS pushgrasp::viz)
pushgrasp_add_test(overview_test SOURCES overview_test.cc DEPS pushgrasp::viz pushgrasp::testing)
pushgrasp_add_test(plot_test SOURCES plot_test.cc DEPS pushgrasp::viz)
