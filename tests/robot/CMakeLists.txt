# tests of robot: the skills' logic against fakes and GoogleMock mocks of the interfaces
foreach(name interfaces kinematics teach_in skills collection)
  pushgrasp_add_test(robot_${name}_test SOURCES ${name}_test.cc DEPS pushgrasp::robot)
endforeach()
