# The PCL reference backend of S1 (the paper's method): kept apart from core, which is Eigen only.
pushgrasp_add_library(reference
  SOURCES src/pcl_segmenter.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS pushgrasp_pcl)
