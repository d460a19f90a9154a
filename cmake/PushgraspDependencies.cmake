# Every third-party dependency, found once. Install them with scripts/install-deps.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters segmentation search kdtree sample_consensus)

if(PUSHGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PUSHGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(PUSHGRASP_BUILD_SIM)
  include(PushgraspMujoco)
  if(NOT PUSHGRASP_MUJOCO_FOUND)
    message(FATAL_ERROR "MuJoCo not found: no mujoco CMake package, MUJOCO_LIBRARY="
      "${MUJOCO_LIBRARY}, MUJOCO_INCLUDE_DIR=${MUJOCO_INCLUDE_DIR} (scripts/install-deps)")
  endif()
  find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
  # The renderer loads OSMesa (and the LLVM under it) with dlopen on first use, so programs that
  # never render do not map it: the header, libdl and the library's real path only.
  get_filename_component(OSMESA_LIBRARY_REAL ${OSMESA_LIBRARY} REALPATH)
  add_library(pushgrasp_osmesa INTERFACE)
  target_link_libraries(pushgrasp_osmesa INTERFACE ${CMAKE_DL_LIBS})
  target_include_directories(pushgrasp_osmesa INTERFACE ${OSMESA_INCLUDE_DIR})
  target_compile_definitions(pushgrasp_osmesa INTERFACE
    PUSHGRASP_OSMESA_LIBRARY="${OSMESA_LIBRARY_REAL}")
endif()
if(PUSHGRASP_BUILD_PYTHON)
  # Debian's interpreter, whose lib/python3/dist-packages the module installs into, ahead of any
  # other python3 on the PATH (pyenv, a venv); -DPython3_EXECUTABLE=... picks another.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 REQUIRED CONFIG)
endif()

# PCL's exported targets drag in VTK/MPI; wrap only the parts we use in one interface target.
add_library(pushgrasp_pcl INTERFACE)
target_include_directories(pushgrasp_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(pushgrasp_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(pushgrasp_pcl INTERFACE ${PCL_DEFINITIONS})
