#include "pushgrasp/viz/draw.h"

#include <gtest/gtest.h>

#include <set>

namespace pushgrasp::viz {
namespace {

int Count(const RgbImage& img, Rgb c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += GetPixel(img, x, y) == c;
  }
  return n;
}

TEST(DrawTest, LineCoversItsEndPointsAndClips) {
  RgbImage img = MakeImage(20, 10);
  DrawLine(img, 2, 3, 15, 3, kRed);
  EXPECT_EQ(GetPixel(img, 2, 3), kRed);
  EXPECT_EQ(GetPixel(img, 15, 3), kRed);
  EXPECT_EQ(GetPixel(img, 9, 3), kRed);
  EXPECT_EQ(Count(img, kRed), 14);
  DrawLine(img, -100, -60, 300, 190, kGreen, 3);  // crosses the image, clipped
  EXPECT_GT(Count(img, kGreen), 10);
  DrawLine(img, 0, 0, NAN, 5, kBlue);  // ignored
  EXPECT_EQ(Count(img, kBlue), 0);
}

TEST(DrawTest, BlendingAndRectangles) {
  RgbImage img = MakeImage(4, 4, kBlack);
  SetPixel(img, 1, 1, kWhite, 0.5f);
  EXPECT_EQ(GetPixel(img, 1, 1), (Rgb{128, 128, 128}));
  FillRect(img, -5, -5, 2, 2, kRed);
  EXPECT_EQ(Count(img, kRed), 4);
  SetPixel(img, 10, 10, kRed);  // outside: ignored
}

TEST(DrawTest, TextDrawsKnownGlyphs) {
  RgbImage img = MakeImage(80, 10);
  DrawText(img, 0, 0, "#12 OK", kWhite);
  EXPECT_GT(Count(img, kWhite), 30);
  EXPECT_EQ(TextWidth("#12 OK"), 35);
  RgbImage blank = MakeImage(20, 10);
  DrawText(blank, 0, 0, "~~", kWhite);
  EXPECT_EQ(Count(blank, kWhite), 0);
}

TEST(DrawTest, ColourMaps) {
  EXPECT_LT(Turbo(0.0f)[0], 80);   // dark blue-ish start
  EXPECT_GT(Turbo(1.0f)[0], 100);  // red end
  EXPECT_EQ(Turbo(-1.0f), Turbo(0.0f));
  std::set<Rgb> colours;
  for (int k = 1; k <= 12; ++k) colours.insert(LabelColour(k));
  EXPECT_EQ(colours.size(), 12u);
  EXPECT_EQ(LabelColour(0), (Rgb{128, 128, 128}));
}

}  // namespace
}  // namespace pushgrasp::viz
