# The experiments harness's pure parts: trial plans, results CSV, statistics, report text, and
# the object-level scoring of segmentations.
pushgrasp_add_library(eval
  SOURCES src/plan.cc src/results.cc src/aggregate.cc src/report.cc src/report_page.cc
    src/segmentation_score.cc src/failures.cc
  PUBLIC_DEPS nlohmann_json::nlohmann_json)
