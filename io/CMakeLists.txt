pushgrasp_add_library(io
  SOURCES
    src/atomic_file.cc
    src/text_file.cc
    src/module_loader.cc
    src/pcd_loader.cc
    src/image.cc
    src/camera_info.cc
    src/config.cc
  PUBLIC_DEPS pushgrasp::core
  PRIVATE_DEPS yaml-cpp PNG::PNG TIFF::TIFF ${CMAKE_DL_LIBS})
# LoadModule looks for the installed modules relative to the image holding io: from <bindir> (io
# linked statically into an executable) or from <libdir> (libpushgrasp_io.so).
file(RELATIVE_PATH modules_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${PUSHGRASP_INSTALL_MODULEDIR})
file(RELATIVE_PATH modules_from_libdir ${CMAKE_INSTALL_FULL_LIBDIR}
  ${CMAKE_INSTALL_PREFIX}/${PUSHGRASP_INSTALL_MODULEDIR})
set_property(SOURCE src/module_loader.cc APPEND PROPERTY COMPILE_DEFINITIONS
  PUSHGRASP_MODULES_FROM_BINDIR="${modules_from_bindir}"
  PUSHGRASP_MODULES_FROM_LIBDIR="${modules_from_libdir}")

# PCD and PLY through PCL: a shared module loaded on first use (src/pcd_module.h), so that only
# the programs that read or write point cloud files map PCL.
pushgrasp_add_module(io_pcl LOADER pushgrasp_io DEFINE PUSHGRASP_IO_PCL_MODULE
  SOURCES src/pcd.cc src/atomic_file.cc
  DEPS pushgrasp_pcl)
