# Helpers shared by every layer: warnings and C++20 per target, never as global flags.

set(PUSHGRASP_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/..)
# The real captures the tests and examples use, vendored with their licences (data/real/SOURCES.md).
set(PUSHGRASP_REAL_DATA_DIR "${PUSHGRASP_SOURCE_DIR}/data/real")

function(pushgrasp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
endfunction()

# pushgrasp_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines pushgrasp_<name> with alias pushgrasp::<name>, headers under <dir>/include.
function(pushgrasp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pushgrasp_${name} ${ARG_SOURCES})
  add_library(pushgrasp::${name} ALIAS pushgrasp_${name})
  target_include_directories(pushgrasp_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(pushgrasp_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  pushgrasp_target_defaults(pushgrasp_${name})
endfunction()

# pushgrasp_add_test(<name> SOURCES ... [DEPS ...] [TIMEOUT s]): one GoogleTest executable
# registered with CTest; each test case times out after TIMEOUT seconds (default 300).
function(pushgrasp_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PUSHGRASP_REAL_DATA_DIR="${PUSHGRASP_REAL_DATA_DIR}"
    PUSHGRASP_SOURCE_DIR="${PUSHGRASP_SOURCE_DIR}")
  pushgrasp_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()
