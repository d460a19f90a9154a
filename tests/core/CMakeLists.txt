pushgrasp_add_test(types_test SOURCES types_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(segmentation_test SOURCES perception/segmentation_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(organized_segmenter_test SOURCES perception/organized_segmenter_test.cc
  DEPS pushgrasp::core pushgrasp::testing)
pushgrasp_add_test(box_fit_test SOURCES grasp/box_fit_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(hypotheses_test SOURCES grasp/hypotheses_test.cc
  DEPS pushgrasp::core pushgrasp::testing)
pushgrasp_add_test(temporal_filter_test SOURCES filter/temporal_filter_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(pixel_outliers_test SOURCES perception/pixel_outliers_test.cc DEPS pushgrasp::core)
target_include_directories(pixel_outliers_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_include_directories(organized_segmenter_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
pushgrasp_add_test(random_test SOURCES random_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(selection_test SOURCES action/selection_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(push_test SOURCES push/push_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(pipeline_test SOURCES pipeline/pipeline_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(allocation_test SOURCES perception/allocation_test.cc
  DEPS pushgrasp::core pushgrasp::testing pushgrasp::allocation_counter)
pushgrasp_add_test(workspace_test SOURCES perception/workspace_test.cc DEPS pushgrasp::core)
pushgrasp_add_test(concave_split_test SOURCES perception/concave_split_test.cc
  DEPS pushgrasp::core pushgrasp::eval pushgrasp::testing)
target_include_directories(concave_split_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
pushgrasp_add_test(scan_views_test SOURCES scan/scan_views_test.cc DEPS pushgrasp::core)
