# tests of reference
pushgrasp_add_test(pcl_segmenter_test SOURCES pcl_segmenter_test.cc
  DEPS pushgrasp::reference pushgrasp::testing)
pushgrasp_add_test(pcl_segmenter_loader_test SOURCES pcl_segmenter_loader_test.cc
  DEPS pushgrasp::reference pushgrasp::testing)
pushgrasp_add_test(lccp_segmenter_test SOURCES lccp_segmenter_test.cc
  DEPS pushgrasp::reference pushgrasp::testing)
