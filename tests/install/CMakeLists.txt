# The install, end to end (install_test.sh): needs the whole tree built, as `cmake --install` does.
# The consumer is built with this build's compilers and generator.
add_test(NAME install_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR}
  -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}
  -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 300)
if(TARGET pushgrasp_python)
  set_tests_properties(install_test PROPERTIES ENVIRONMENT PUSHGRASP_PYTHON=${Python3_EXECUTABLE})
endif()
