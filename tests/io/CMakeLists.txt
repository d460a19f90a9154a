# tests of io
pushgrasp_add_test(atomic_file_test SOURCES atomic_file_test.cc DEPS pushgrasp::io)
pushgrasp_add_test(text_file_test SOURCES text_file_test.cc DEPS pushgrasp::io)
pushgrasp_add_test(pcd_test SOURCES pcd_test.cc DEPS pushgrasp::io)
pushgrasp_add_test(image_test SOURCES image_test.cc DEPS pushgrasp::io TIFF::TIFF)
pushgrasp_add_test(camera_info_test SOURCES camera_info_test.cc DEPS pushgrasp::io)
pushgrasp_add_test(config_test SOURCES config_test.cc DEPS pushgrasp::io yaml-cpp)
pushgrasp_add_test(pcd_loader_test SOURCES pcd_loader_test.cc DEPS pushgrasp::io pushgrasp::testing)
pushgrasp_add_test(module_loader_test SOURCES module_loader_test.cc DEPS pushgrasp::io)
target_compile_definitions(module_loader_test PRIVATE
  PUSHGRASP_IO_PCL_MODULE="$<TARGET_FILE:pushgrasp_io_pcl>"
  PUSHGRASP_IO_SHARED=$<STREQUAL:$<TARGET_PROPERTY:pushgrasp_io,TYPE>,SHARED_LIBRARY>)
