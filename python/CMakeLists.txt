# The Python module `pushgrasp` (src/module.cc): one extension file, <build>/python/pushgrasp.*.so,
# over the core, io and reference libraries (and the PCL modules io finds beside libpushgrasp_io).
# From the build tree: PYTHONPATH=<build>/python.
pybind11_add_module(pushgrasp_python MODULE NO_EXTRAS src/module.cc)
set_target_properties(pushgrasp_python PROPERTIES OUTPUT_NAME pushgrasp)
target_link_libraries(pushgrasp_python PRIVATE pushgrasp::core pushgrasp::io pushgrasp::reference)
pushgrasp_target_defaults(pushgrasp_python)
# With static libraries (BUILD_SHARED_LIBS off) they are linked into the module: position-
# independent, and their symbols kept inside it so they never bind to another extension's copies.
if(NOT BUILD_SHARED_LIBS)
  set_target_properties(pushgrasp_io pushgrasp_reference PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_options(pushgrasp_python PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:LINKER:--exclude-libs,ALL>)
endif()

set(PUSHGRASP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where cmake --install puts the Python module, relative to the prefix (Debian's system python3 \
reads /usr/lib/python3/dist-packages)")
install(TARGETS pushgrasp_python LIBRARY DESTINATION ${PUSHGRASP_PYTHON_INSTALL_DIR})
# Installed, the module finds the shared libraries in <libdir> relative to itself.
file(RELATIVE_PATH libdir_from_python ${CMAKE_INSTALL_PREFIX}/${PUSHGRASP_PYTHON_INSTALL_DIR}
  ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(pushgrasp_python PROPERTIES INSTALL_RPATH "$ORIGIN/${libdir_from_python}")

if(PUSHGRASP_BUILD_TESTS)
  # pytest on the module in the build tree; PUSHGRASP_CLI lets it compare with `pushgrasp detect`.
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(env PYTHONPATH=$<TARGET_FILE_DIR:pushgrasp_python> PYTHONDONTWRITEBYTECODE=1
    PUSHGRASP_CLI=$<TARGET_FILE:pushgrasp> PUSHGRASP_REAL_DATA_DIR=${PUSHGRASP_REAL_DATA_DIR})
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${env}")
endif()
