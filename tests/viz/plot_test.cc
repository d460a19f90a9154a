#include "pushgrasp/viz/plot.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pushgrasp::viz
