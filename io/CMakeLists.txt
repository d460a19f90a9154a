pushgrasp_add_library(io
  SOURCES
    src/atomic_file.cc
    src/pcd.cc
    src/image.cc
    src/camera_info.cc
    src/config.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS pushgrasp_pcl yaml-cpp PNG::PNG TIFF::TIFF)
