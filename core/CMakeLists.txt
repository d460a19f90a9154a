pushgrasp_add_library(core
  SOURCES
    src/types.cc
    src/random.cc
    src/perception/segmentation.cc
    src/perception/organized_segmenter.cc
    src/perception/concave_split.cc
    src/perception/pixel_outliers.cc
    src/perception/workspace.cc
    src/grasp/box_fit.cc
    src/action/selection.cc
    src/push/push.cc
    src/pipeline/pipeline.cc
    src/scan/scan_views.cc
    src/grasp/hypotheses.cc
    src/filter/temporal_filter.cc
  PUBLIC_DEPS Eigen3::Eigen)
# The per-pixel kernels are written to vectorize; ask for it on those files only.
set_source_files_properties(src/perception/pixel_outliers.cc src/perception/organized_segmenter.cc
  src/perception/concave_split.cc src/grasp/box_fit.cc
  PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-O3;-fno-math-errno>")
# Vector values cross only internal inlined functions there, so GCC's ABI note does not apply.
set_property(SOURCE src/perception/pixel_outliers.cc src/perception/organized_segmenter.cc
  src/perception/concave_split.cc src/grasp/box_fit.cc APPEND PROPERTY COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>")
# Core is position-independent (a shared library by default, and linked by the PCL modules),
# optimised as in an executable: none of its symbols is ever interposed, so calls inline within a
# file (-fno-semantic-interposition) and go straight to their target across files instead of
# through the PLT (-Bsymbolic-functions, shared builds).
set_target_properties(pushgrasp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(pushgrasp_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
if(BUILD_SHARED_LIBS)
  target_link_options(pushgrasp_core PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:LINKER:-Bsymbolic-functions>)
endif()
