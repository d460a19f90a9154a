# The Python module `pushgrasp` (src/module.cc): one extension file, <build>/python/pushgrasp.*.so,
# with core, io and reference linked in statically, so it needs nothing of ours beside it but the
# PCL modules io and reference dlopen on demand. From the build tree: PYTHONPATH=<build>/python.
pybind11_add_module(pushgrasp_python MODULE NO_EXTRAS src/module.cc)
set_target_properties(pushgrasp_python PROPERTIES OUTPUT_NAME pushgrasp)
target_link_libraries(pushgrasp_python PRIVATE pushgrasp::core pushgrasp::io pushgrasp::reference)
pushgrasp_target_defaults(pushgrasp_python)
# Static archives linked into a shared object must be position-independent (core already is).
set_target_properties(pushgrasp_io pushgrasp_reference PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Export only PyInit_pushgrasp: the libraries' symbols stay inside the module, so they can never
# bind to another extension's copies.
target_link_options(pushgrasp_python PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:LINKER:--exclude-libs,ALL>)

set(PUSHGRASP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where cmake --install puts the Python module, relative to the prefix (Debian's system python3 \
reads /usr/lib/python3/dist-packages)")
install(TARGETS pushgrasp_python LIBRARY DESTINATION ${PUSHGRASP_PYTHON_INSTALL_DIR})

if(PUSHGRASP_BUILD_TESTS)
  # pytest on the module in the build tree; PUSHGRASP_CLI lets it compare with `pushgrasp detect`.
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(env PYTHONPATH=$<TARGET_FILE_DIR:pushgrasp_python> PYTHONDONTWRITEBYTECODE=1
    PUSHGRASP_CLI=$<TARGET_FILE:pushgrasp> PUSHGRASP_REAL_DATA_DIR=${PUSHGRASP_REAL_DATA_DIR})
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${env}")
endif()
