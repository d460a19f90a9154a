# The PCL reference backend of S1 (the paper's method): kept apart from core, which is Eigen only.
# The library itself does not link PCL: the pipeline is a shared module loaded on the first
# PclSegmenter (src/pcl_segmenter_module.h), so that only the programs that use it map PCL.
pushgrasp_add_library(reference
  SOURCES src/pcl_segmenter_loader.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS ${CMAKE_DL_LIBS})

add_library(pushgrasp_reference_pcl MODULE src/pcl_segmenter.cc)
target_link_libraries(pushgrasp_reference_pcl PRIVATE pushgrasp::core pushgrasp_pcl)
pushgrasp_target_defaults(pushgrasp_reference_pcl)
target_compile_definitions(pushgrasp_reference PRIVATE
  PUSHGRASP_REFERENCE_PCL_MODULE="$<TARGET_FILE:pushgrasp_reference_pcl>")
# Every program that links reference can load the module: it is built first.
add_dependencies(pushgrasp_reference pushgrasp_reference_pcl)
