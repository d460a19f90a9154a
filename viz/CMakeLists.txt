pushgrasp_add_library(viz
  SOURCES src/draw.cc src/overview.cc src/plot.cc
  PUBLIC_DEPS pushgrasp::core pushgrasp::io)
