# tests of sim
foreach(name simulation renderer)
  pushgrasp_add_test(sim_${name}_test SOURCES ${name}_test.cc DEPS pushgrasp::sim)
endforeach()
