# The PCL reference backend of S1 (the paper's method): kept apart from core, which is Eigen only.
# The library itself does not link PCL: the pipeline is a shared module loaded on the first
# PclSegmenter (src/pcl_segmenter_module.h), so that only the programs that use it map PCL. io
# finds and loads it (LoadModule).
pushgrasp_add_library(reference
  SOURCES src/pcl_segmenter_loader.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS pushgrasp::io)

pushgrasp_add_module(reference_pcl LOADER pushgrasp_reference DEFINE PUSHGRASP_REFERENCE_PCL_MODULE
  SOURCES src/pcl_segmenter.cc src/lccp_segmenter.cc
  DEPS pushgrasp_pcl)
