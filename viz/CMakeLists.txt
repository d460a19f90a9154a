pushgrasp_add_library(viz
  SOURCES src/draw.cc src/overview.cc
  PUBLIC_DEPS pushgrasp::core pushgrasp::io)
