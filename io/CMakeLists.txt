pushgrasp_add_library(io
  SOURCES
    src/atomic_file.cc
    src/pcd_loader.cc
    src/image.cc
    src/camera_info.cc
    src/config.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS yaml-cpp PNG::PNG TIFF::TIFF ${CMAKE_DL_LIBS})

# PCD and PLY through PCL: a shared module loaded on first use (src/pcd_module.h), so that only
# the programs that read or write point cloud files map PCL.
add_library(pushgrasp_io_pcl MODULE src/pcd.cc src/atomic_file.cc)
target_include_directories(pushgrasp_io_pcl PRIVATE include)
target_link_libraries(pushgrasp_io_pcl PRIVATE pushgrasp::core pushgrasp_pcl)
pushgrasp_target_defaults(pushgrasp_io_pcl)
target_compile_definitions(pushgrasp_io PRIVATE
  PUSHGRASP_IO_PCL_MODULE="$<TARGET_FILE:pushgrasp_io_pcl>")
# Every program that links io can load the module: it is built first.
add_dependencies(pushgrasp_io pushgrasp_io_pcl)
