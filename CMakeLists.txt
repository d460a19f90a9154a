cmake_minimum_required(VERSION 3.25)
project(pushgrasp VERSION 0.1.0 LANGUAGES C CXX)

option(PUSHGRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PUSHGRASP_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(PUSHGRASP_BUILD_SIM "Build the MuJoCo simulation" ON)
option(PUSHGRASP_BUILD_EXAMPLES "Build the examples (examples/custom_robot)" ON)
option(PUSHGRASP_BUILD_PYTHON "Build the Python module pushgrasp (pybind11)" ON)
# libFuzzer targets for the readers (fuzz/); clang only. Build them in a sanitizer build (the asan
# preset compiles everything with -fsanitize=fuzzer-no-link for their coverage).
option(PUSHGRASP_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
option(PUSHGRASP_CCACHE "Compile through ccache when it is installed" ON)
# Shared libraries by default: libpushgrasp_io.so and libpushgrasp_reference.so then find the PCL
# modules beside themselves in a moved prefix whatever program links them (static, io would sit
# inside that program, which may be anywhere), the modules share the one core, and the Python
# module links the libraries instead of carrying them. Core keeps its static speed
# (core/CMakeLists.txt; measured in docs/PERFORMANCE.md).
option(BUILD_SHARED_LIBS "Build the pushgrasp libraries shared" ON)

# Paths relative to the source tree in the cache key, so clones and worktrees share their objects.
find_program(PUSHGRASP_CCACHE_PROGRAM ccache)
if(PUSHGRASP_CCACHE AND PUSHGRASP_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${PUSHGRASP_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PushgraspTargets)
include(PushgraspDependencies)

if(PUSHGRASP_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(reference)
add_subdirectory(viz)
add_subdirectory(robot)
add_subdirectory(eval)
if(PUSHGRASP_BUILD_SIM)
  add_subdirectory(sim)
endif()
# Fixtures and measuring helpers for the tests, the benchmarks and `pushgrasp bench`.
add_subdirectory(tests/testing)
add_subdirectory(apps)
if(PUSHGRASP_BUILD_EXAMPLES)
  add_subdirectory(examples/custom_robot)
endif()
if(PUSHGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PUSHGRASP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The fuzz targets, and (with the tests) the replay of their regression inputs.
if(PUSHGRASP_BUILD_TESTS OR PUSHGRASP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(PUSHGRASP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# `cmake --install`: the data, the licences and the CMake package (the targets install themselves),
# and `cpack -G DEB`.
include(PushgraspInstall)
include(PushgraspPackaging)
