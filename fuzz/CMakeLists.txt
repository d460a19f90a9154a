# Fuzz targets of the readers (one fuzz_<name>.cc each, listed with their seeds in targets.txt).
# With PUSHGRASP_BUILD_FUZZERS (clang): the libFuzzer programs fuzz_<name>, which scripts/fuzz runs.
# With the tests: fuzz_<name>_replay, the same target under a plain main, and the ctest test
# fuzz_replay_<name> that replays every input of fuzz/regressions/<name>/ (crashers once found)
# and the seeds, so that a crash fixed once stays fixed.

if(PUSHGRASP_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PUSHGRASP_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
endif()

add_library(pushgrasp_fuzz_input STATIC fuzz_input.cc)
pushgrasp_target_defaults(pushgrasp_fuzz_input)
if(PUSHGRASP_BUILD_TESTS)
  add_library(pushgrasp_fuzz_replay_main OBJECT replay_main.cc)
  pushgrasp_target_defaults(pushgrasp_fuzz_replay_main)
endif()

file(STRINGS targets.txt lines REGEX "^[a-z]")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
  list(POP_FRONT fields name)
  set(seeds)
  foreach(dir IN LISTS fields)
    list(APPEND seeds ${PROJECT_SOURCE_DIR}/${dir})
  endforeach()
  if(name MATCHES "^(mesh_ply|scenario|vpg)$")
    if(NOT PUSHGRASP_BUILD_SIM)
      continue()
    endif()
    set(deps pushgrasp::sim)
  else()
    set(deps pushgrasp::io)
  endif()
  # The target compiled once, for both programs.
  add_library(fuzz_${name}_target OBJECT fuzz_${name}.cc)
  target_link_libraries(fuzz_${name}_target PUBLIC pushgrasp_fuzz_input ${deps})
  pushgrasp_target_defaults(fuzz_${name}_target)
  if(PUSHGRASP_BUILD_FUZZERS)
    add_executable(fuzz_${name})
    target_link_libraries(fuzz_${name} PRIVATE fuzz_${name}_target)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(PUSHGRASP_BUILD_TESTS)
    add_executable(fuzz_${name}_replay)
    target_link_libraries(fuzz_${name}_replay PRIVATE fuzz_${name}_target
      pushgrasp_fuzz_replay_main)
    add_test(NAME fuzz_replay_${name}
      COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${seeds})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
  endif()
endforeach()
