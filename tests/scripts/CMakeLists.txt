# scripts/slurm-local and `eval --plan` through a real Slurm job array (skipped without root or
# Slurm; CI has both).
if(TARGET pushgrasp AND PUSHGRASP_BUILD_SIM)
  add_test(NAME slurm_local_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_local_test.sh
    $<TARGET_FILE:pushgrasp> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_local_test PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
