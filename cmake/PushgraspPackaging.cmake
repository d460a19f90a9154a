# `cpack -G DEB` in a configured and built tree: pushgrasp_<version>_amd64.deb, installing under
# /usr every install() rule of the project (one package, no components: the Python module's rule
# is packaged like the rest). The shared libraries' dependencies come from dpkg-shlibdeps
# (dpkg-dev); the rest are named here: OSMesa, which the renderer dlopens, Python and numpy for the
# Python module, and the -dev packages that pushgrasp-config.cmake finds again, so that a project
# builds against the installed package.
set(CPACK_PACKAGE_NAME pushgrasp)
set(CPACK_PACKAGE_VENDOR "pushgrasp")
set(CPACK_PACKAGE_CONTACT "pushgrasp maintainers <pushgrasp@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Push and grasp unknown stones with depth and force only, with a MuJoCo simulation")
set(CPACK_PACKAGE_DESCRIPTION "The pushgrasp command line (detect, sim, run, eval, bench), its \
libraries with their headers and CMake package (find_package(pushgrasp CONFIG)), the scenarios \
and the teach-in data.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(deb_depends libeigen3-dev libyaml-cpp-dev libpng-dev libtiff-dev nlohmann-json3-dev)
if(PUSHGRASP_BUILD_SIM)
  list(APPEND deb_depends libosmesa6 libmujoco-dev)
endif()
if(TARGET pushgrasp_python)
  # The extension is built for one Python minor version and hands out numpy arrays.
  set(py ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
  math(EXPR py_next "${Python3_VERSION_MINOR} + 1")
  list(APPEND deb_depends "python3 (>= ${py}~)" "python3 (<< ${Python3_VERSION_MAJOR}.${py_next})"
    python3-numpy)
endif()
list(JOIN deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)

include(CPack)
