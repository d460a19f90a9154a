# Shared fixtures for tests and benchmarks: synthetic scenes built in code and their scoring, the
# CLI runner, and the measuring helpers (also used by `pushgrasp bench`). Static: the installed CLI
# carries what it uses.
add_library(pushgrasp_testing STATIC synthetic_scene.cc cli.cc segmentation_score.cc measure.cc)
add_library(pushgrasp::testing ALIAS pushgrasp_testing)
target_include_directories(pushgrasp_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pushgrasp_testing PUBLIC pushgrasp::core PRIVATE pushgrasp::eval)
pushgrasp_target_defaults(pushgrasp_testing)
# Counting replacements of every global operator new/delete (allocation_counter.h): an object
# library, so they replace the operators only in the executables that link it.
add_library(pushgrasp_allocation_counter OBJECT allocation_counter.cc)
add_library(pushgrasp::allocation_counter ALIAS pushgrasp_allocation_counter)
target_include_directories(pushgrasp_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
pushgrasp_target_defaults(pushgrasp_allocation_counter)

if(PUSHGRASP_BUILD_TESTS)
  pushgrasp_add_test(synthetic_scene_test SOURCES synthetic_scene_test.cc DEPS pushgrasp::testing)
  pushgrasp_add_test(segmentation_score_test SOURCES segmentation_score_test.cc
    DEPS pushgrasp::testing)
  pushgrasp_add_test(measure_test SOURCES measure_test.cc DEPS pushgrasp::testing)
  pushgrasp_add_test(allocation_counter_test SOURCES allocation_counter_test.cc
    DEPS pushgrasp::allocation_counter)
endif()
