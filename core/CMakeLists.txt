pushgrasp_add_library(core
  SOURCES
    src/types.cc
    src/perception/segmentation.cc
    src/perception/organized_segmenter.cc
    src/grasp/box_fit.cc
    src/grasp/hypotheses.cc
    src/filter/temporal_filter.cc
  PUBLIC_DEPS Eigen3::Eigen)
