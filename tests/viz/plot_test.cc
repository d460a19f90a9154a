#include "pushgrasp/viz/plot.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace pushgrasp::viz {
namespace {

int CountColour(const RgbImage& img, Rgb c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += GetPixel(img, x, y) == c;
  }
  return n;
}

TEST(RenderLinePlotTest, DrawsEverySeries) {
  PlotSeries a{"PCL", kRed, {1, 2, 3}, {10, 100, 1000}};
  PlotSeries b{"ORGANIZED", kBlue, {1, 2, 3}, {0.1, 0.2, 0.4}};
  PlotParams p;
  p.title = "COST";
  p.log_y = true;
  const RgbImage img = RenderLinePlot({a, b}, p);
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 500);
  EXPECT_GT(CountColour(img, kRed), 50);
  EXPECT_GT(CountColour(img, kBlue), 50);
}

TEST(RenderLinePlotTest, LinearAxisAndEmptyInput) {
  PlotParams p;
  EXPECT_NO_THROW(RenderLinePlot({}, p));
  PlotSeries a{"A", kGreen, {0, 1}, {0, 1}};
  EXPECT_GT(CountColour(RenderLinePlot({a}, p), kGreen), 20);
}

TEST(RenderLinePlotTest, RejectsBadInput) {
  PlotSeries bad{"A", kGreen, {0, 1}, {0}};
  EXPECT_THROW(RenderLinePlot({bad}, PlotParams{}), std::invalid_argument);
  PlotParams tiny;
  tiny.width = 100;
  EXPECT_THROW(RenderLinePlot({}, tiny), std::invalid_argument);
}

TEST(RenderBarChartTest, BarHeightsFollowTheValues) {
  BarSeries a{"MEASURED", kBlue, {1.0, 4.0}, {}, {}};
  BarSeries b{"PAPER", kRed, {2.0, std::numeric_limits<double>::quiet_NaN()}, {}, {}};
  const RgbImage img = RenderBarChart({"PUSH", "NO PUSH"}, {a, b}, PlotParams{});
  // The column through the middle of each blue bar: the second is 4x as tall as the first.
  const auto height = [&](int x) {
    int n = 0;
    for (int y = 0; y < img.height; ++y) n += GetPixel(img, x, y) == kBlue;
    return n;
  };
  const int group = (800 - 20 - 80) / 2;
  const int bar = static_cast<int>(0.8 * group / 2);
  const int x_a0 = 80 + static_cast<int>(0.1 * group) + bar / 2;
  const int x_a1 = x_a0 + group;
  EXPECT_NEAR(static_cast<double>(height(x_a1)) / height(x_a0), 4.0, 0.1);
  EXPECT_EQ(height(x_a0 + bar), 0);  // the red bar, not blue
  EXPECT_GT(CountColour(img, kRed), 100);
}

TEST(RenderBarChartTest, ErrorBarsAndBadInput) {
  BarSeries a{"A", kGreen, {2.0}, {1.0}, {3.0}};
  EXPECT_GT(CountColour(RenderBarChart({"X"}, {a}, PlotParams{}), kGreen), 100);
  BarSeries wrong{"A", kGreen, {1.0, 2.0}, {}, {}};
  EXPECT_THROW(RenderBarChart({"X"}, {wrong}, PlotParams{}), std::invalid_argument);
  BarSeries half{"A", kGreen, {1.0}, {0.5}, {}};
  EXPECT_THROW(RenderBarChart({"X"}, {half}, PlotParams{}), std::invalid_argument);
  EXPECT_NO_THROW(RenderBarChart({}, {}, PlotParams{}));
}

}  // namespace
}  // namespace pushgrasp::viz
