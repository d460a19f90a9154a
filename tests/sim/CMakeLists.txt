# tests of sim
foreach(name random mesh world scenario vpg simulation renderer camera_model sim_camera)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    pushgrasp_add_test(sim_${name}_test SOURCES ${name}_test.cc DEPS pushgrasp::sim)
  endif()
endforeach()
