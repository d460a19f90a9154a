#pragma once
// A tiny raster canvas for the pictures pushgrasp writes: lines, discs, rectangles, digits and
// colour maps on an 8-bit RGB image. Everything clips at the image border.

#include <array>
#include <cstdint>
#include <string_view>

#include "pushgrasp/io/image.h"

namespace pushgrasp::viz {

using Rgb = std::array<std::uint8_t, 3>;

inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kGreen{40, 220, 60};
inline constexpr Rgb kRed{235, 40, 40};
inline constexpr Rgb kYellow{255, 215, 0};
inline constexpr Rgb kBlue{40, 120, 255};

/// An RGB image filled with `fill`.
RgbImage MakeImage(int width, int height, Rgb fill = kBlack);

/// The colour of pixel (x, y); the pixel must be inside the image.
Rgb GetPixel(const RgbImage& image, int x, int y);
/// Sets a pixel, blending with weight `alpha` in [0, 1]; pixels outside are ignored.
void SetPixel(RgbImage& image, int x, int y, Rgb colour, float alpha = 1.0f);
/// A line of the given thickness in pixels (float end points, clipped).
void DrawLine(RgbImage& image, float x0, float y0, float x1, float y1, Rgb colour,
              int thickness = 1);
void FillDisc(RgbImage& image, float cx, float cy, float radius, Rgb colour);
void FillRect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb colour, float alpha = 1.0f);
/// Draws text (digits, upper-case letters, space and . - : / % =) with a 5x7 font scaled by
/// `scale`, top-left at (x, y). Unknown characters are drawn as blanks.
void DrawText(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);
/// Width in pixels of DrawText's output.
int TextWidth(std::string_view text, int scale = 1);

/// The turbo colour map at t in [0, 1] (clamped).
Rgb Turbo(float t);
/// A distinct colour for a label k >= 1 (golden-angle hues); 0 is grey.
Rgb LabelColour(int k);

}  // namespace pushgrasp::viz
