# tests of eval (the pure parts of the experiments harness); apps/eval is tested in tests/apps.
pushgrasp_add_test(plan_test SOURCES plan_test.cc DEPS pushgrasp::eval)
pushgrasp_add_test(results_test SOURCES results_test.cc DEPS pushgrasp::eval)
pushgrasp_add_test(aggregate_test SOURCES aggregate_test.cc DEPS pushgrasp::eval)
pushgrasp_add_test(report_test SOURCES report_test.cc DEPS pushgrasp::eval)
pushgrasp_add_test(eval_segmentation_score_test SOURCES segmentation_score_test.cc
  DEPS pushgrasp::eval)
pushgrasp_add_test(report_page_test SOURCES report_page_test.cc DEPS pushgrasp::eval)
pushgrasp_add_test(failures_test SOURCES failures_test.cc DEPS pushgrasp::eval)
