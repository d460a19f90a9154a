# Helpers shared by every layer: warnings and C++20 per target, never as global flags.

include(GNUInstallDirs)

set(PUSHGRASP_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/..)
# The installed layout: the dlopen'd modules in their own folder of <libdir>, the data in
# <datadir>/pushgrasp with the source tree's relative paths (a scenario names the files it uses
# relative to itself), the CMake package in <libdir>/cmake/pushgrasp.
set(PUSHGRASP_INSTALL_MODULEDIR ${CMAKE_INSTALL_LIBDIR}/pushgrasp)
set(PUSHGRASP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/pushgrasp)
set(PUSHGRASP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pushgrasp)
# The real captures the tests and examples use, vendored with their licences (data/real/SOURCES.md).
set(PUSHGRASP_REAL_DATA_DIR "${PUSHGRASP_SOURCE_DIR}/data/real")

function(pushgrasp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
endfunction()

# pushgrasp_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines pushgrasp_<name> with alias pushgrasp::<name>, headers under <dir>/include. Installs the
# library and the headers; the target is exported as pushgrasp::<name> (PushgraspInstall.cmake).
# Shared or static as BUILD_SHARED_LIBS says (the top-level CMakeLists.txt gives the reason).
function(pushgrasp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pushgrasp_${name} ${ARG_SOURCES})
  add_library(pushgrasp::${name} ALIAS pushgrasp_${name})
  target_include_directories(pushgrasp_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(pushgrasp_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  pushgrasp_target_defaults(pushgrasp_${name})
  # 0.x: every minor version may change the ABI. The libraries find each other beside themselves.
  set_target_properties(pushgrasp_${name} PROPERTIES EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  install(TARGETS pushgrasp_${name} EXPORT pushgrasp-targets
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# pushgrasp_add_module(<name> LOADER <library> DEFINE <macro> SOURCES ... [DEPS ...])
# The shared module pushgrasp_<name> that <library> dlopens on first use (the PCL parts): linked to
# core and DEPS, installed in PUSHGRASP_INSTALL_MODULEDIR, built before <library>, whose code gets
# the module's build-tree file as <macro> (LoadModule in pushgrasp/io/module_loader.h).
function(pushgrasp_add_module name)
  cmake_parse_arguments(ARG "" "LOADER;DEFINE" "SOURCES;DEPS" ${ARGN})
  add_library(pushgrasp_${name} MODULE ${ARG_SOURCES})
  target_include_directories(pushgrasp_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pushgrasp_${name} PRIVATE pushgrasp::core ${ARG_DEPS})
  pushgrasp_target_defaults(pushgrasp_${name})
  set_target_properties(pushgrasp_${name} PROPERTIES INSTALL_RPATH "$ORIGIN/..")
  install(TARGETS pushgrasp_${name} LIBRARY DESTINATION ${PUSHGRASP_INSTALL_MODULEDIR})
  target_compile_definitions(${ARG_LOADER} PRIVATE
    ${ARG_DEFINE}="$<TARGET_FILE:pushgrasp_${name}>")
  # Every program that links the loader can load the module: it is built first.
  add_dependencies(${ARG_LOADER} pushgrasp_${name})
endfunction()

# The test cases labelled `slow`: the closed-loop runs, evals and sim trials of 10 s or more in a
# release build (Testing/Temporary/CTestCostData.txt). `ctest -LE slow` leaves them out (the
# sanitizer job, scripts/sanitize); the full suite runs them.
set(PUSHGRASP_SLOW_TESTS
  RunTest.ThePileIsMostlyCollectedAndLessWithoutPushing
  RunTest.BoulderNearSideCollectsItsStone
  RunTest.SingleCollectsItsStoneWithOneGrasp
  RunTest.AKilledRunLeavesALogWhoseLinesAllParse
  GraspSurveyTest.EveryStoneOfThePileIsGraspedAloneAcrossBothAxes
  SkillTrialTest.GraspsALoneStoneFromADetectedHypothesis
  EvalTest.TwoEvalsWithTheSameSeedsGiveIdenticalPerTrialResults
  EvalTest.ResumingAnInterruptedEvalRunsOnlyTheMissingTrials
  EvalTest.RunsEveryTrialAsAProcessAndWritesTheResults
  SimCameraTest.DetectFindsScatteredStonesWithS_M
  SimCameraTest.SameSeedSameFrameOtherSeedOtherFrame
  SimGraspSurveyTest.GraspsWithTheTeachInItIsGiven
  SimGraspSurveyTest.TabulatesTheLiftsAndWritesOneCsvRowPerAttempt
  BenchTest.CrowdedSceneGivesTheWholeJsonReport
  ScenarioTest.EverySeedOfEveryPresetIsASceneRedrawnDeterministically
  SimulationTest.FiftyCrowdedStonesSettleWithoutFillingTheContactBuffer
  SimulationTest.EveryPresetSettles
  SimCliTest.SameSeedSameBytesOtherSeedOtherBytes
  SimRobotFaultsTest.*
  RunTest.WithFaultsTheLoopCountsOnlyWhatItHoldsAndLosesNothingFromTheContainer
  RunTest.AFieldLargerThanOneViewIsScannedAndTheBaseRelocatesForAGrasp)

# pushgrasp_add_test(<name> SOURCES ... [DEPS ...] [TIMEOUT s]): one GoogleTest executable
# registered with CTest; each test case times out after TIMEOUT seconds (default 300). Its cases
# in PUSHGRASP_SLOW_TESTS get the label `slow`.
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
  list(JOIN PUSHGRASP_SLOW_TESTS ":" slow)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS slow)
endfunction()
