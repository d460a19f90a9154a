#pragma once
// A small line plot on the raster canvas of draw.h: several series of (x, y) points with markers,
// axes with tick labels, optional log10 y axis, a legend. For the benchmark's scale studies.

#include <string>
#include <vector>

#include "pushgrasp/viz/draw.h"

namespace pushgrasp::viz {

struct PlotSeries {
  std::string name;  ///< legend text (DrawText's character set: digits, upper case, . - : / % =)
  Rgb colour = kBlue;
  std::vector<double> x, y;  ///< same length; points with y <= 0 are skipped on a log axis
};

struct PlotParams {
  int width = 800;
  int height = 500;
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  ///< decades on the y axis
};

/// Renders the series (white background, black axes). Throws std::invalid_argument for series of
/// mismatched x/y lengths or a size below 200 x 150.
RgbImage RenderLinePlot(const std::vector<PlotSeries>& series, const PlotParams& params);

}  // namespace pushgrasp::viz
