#pragma once
// A small line plot on the raster canvas of draw.h: several series of (x, y) points with markers,
// axes with tick labels, optional log10 y axis, a legend. For the benchmark's scale studies. And a
// grouped bar chart with error bars, for the experiments' reports.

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

struct BarSeries {
  std::string name;  ///< legend text (DrawText's character set)
  Rgb colour = kBlue;
  /// One value per category; NaN leaves the bar out.
  std::vector<double> values;
  /// Optional error bars: empty, or one [low, high] per category (NaN: none).
  std::vector<double> low, high;
};

/// Grouped bars: one group per category (label under it), one bar per series in each group, a
/// linear y axis from 0. Throws std::invalid_argument when a series' value or error-bar count
/// differs from the number of categories, or for a size below 200 x 150.
RgbImage RenderBarChart(const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const PlotParams& params);

}  // namespace pushgrasp::viz
