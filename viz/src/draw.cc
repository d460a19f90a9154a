#include "pushgrasp/viz/draw.h"

#include <algorithm>
#include <cmath>

namespace pushgrasp::viz {
namespace {

// 5x7 glyphs, one byte a row, bit 4 = leftmost column.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
};

const Glyph* Find(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return &g;
  }
  return nullptr;
}

std::uint8_t Channel(float v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0f), 0L, 255L));
}

}  // namespace

RgbImage MakeImage(int width, int height, Rgb fill) {
  RgbImage image{width, height, {}};
  image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    std::copy(fill.begin(), fill.end(), image.rgb.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return image;
}

Rgb GetPixel(const RgbImage& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * image.width + x) * 3;
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

void SetPixel(RgbImage& image, int x, int y, Rgb colour, float alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * image.width + x) * 3;
  for (int c = 0; c < 3; ++c) {
    const float v = alpha * colour[c] + (1.0f - alpha) * image.rgb[i + c];
    image.rgb[i + c] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
}

void DrawLine(RgbImage& image, float x0, float y0, float x1, float y1, Rgb colour, int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Liang-Barsky clip against the image grown by the line's thickness.
  const float pad = static_cast<float>(thickness);
  const float lo_x = -pad, lo_y = -pad;
  const float hi_x = static_cast<float>(image.width) + pad;
  const float hi_y = static_cast<float>(image.height) + pad;
  const float dx = x1 - x0, dy = y1 - y0;
  float t0 = 0.0f, t1 = 1.0f;
  const float p[4] = {-dx, dx, -dy, dy};
  const float q[4] = {x0 - lo_x, hi_x - x0, y0 - lo_y, hi_y - y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0f) {
      if (q[k] < 0.0f) return;
      continue;
    }
    const float t = q[k] / p[k];
    if (p[k] < 0.0f) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return;
  }
  const float ax = x0 + t0 * dx, ay = y0 + t0 * dy;
  const float bx = x0 + t1 * dx, by = y0 + t1 * dy;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(bx - ax, by - ay) * 2.0f)));
  const float r = 0.5f * static_cast<float>(thickness - 1);
  for (int s = 0; s <= steps; ++s) {
    const float t = static_cast<float>(s) / static_cast<float>(steps);
    const float x = ax + t * (bx - ax);
    const float y = ay + t * (by - ay);
    if (thickness <= 1) {
      SetPixel(image, static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), colour);
    } else {
      FillDisc(image, x, y, r, colour);
    }
  }
}

void FillDisc(RgbImage& image, float cx, float cy, float radius, Rgb colour) {
  const int x0 = static_cast<int>(std::floor(cx - radius));
  const int x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius));
  const int y1 = static_cast<int>(std::ceil(cy + radius));
  const float r2 = (radius + 0.5f) * (radius + 0.5f);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float dx = static_cast<float>(x) - cx, dy = static_cast<float>(y) - cy;
      if (dx * dx + dy * dy <= r2) SetPixel(image, x, y, colour);
    }
  }
}

void FillRect(RgbImage& image, int x0, int y0, int x1, int y1, Rgb colour, float alpha) {
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      SetPixel(image, x, y, colour, alpha);
    }
  }
}

void DrawText(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale) {
  for (const char c : text) {
    if (const Glyph* g = Find(c)) {
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (g->rows[row] & (0x10 >> col)) {
            FillRect(image, x + col * scale, y + row * scale, x + (col + 1) * scale,
                     y + (row + 1) * scale, colour);
          }
        }
      }
    }
    x += 6 * scale;
  }
}

int TextWidth(std::string_view text, int scale) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * 6 * scale - scale;
}

Rgb Turbo(float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f);
  // Polynomial fit of Google's turbo colour map (Mikhailov, 2019).
  const float r =
      0.13572138f +
      t * (4.61539260f +
           t * (-42.66032258f + t * (132.13108234f + t * (-152.94239396f + t * 59.28637943f))));
  const float g =
      0.09140261f +
      t * (2.19418839f +
           t * (4.84296658f + t * (-14.18503333f + t * (4.27729857f + t * 2.82956604f))));
  const float b =
      0.10667330f +
      t * (12.64194608f +
           t * (-60.58204836f + t * (110.36276771f + t * (-89.90310912f + t * 27.34824973f))));
  return {Channel(r), Channel(g), Channel(b)};
}

Rgb LabelColour(int k) {
  if (k <= 0) return {128, 128, 128};
  const float h = std::fmod(static_cast<float>(k) * 0.618034f, 1.0f) * 6.0f;
  const float s = 0.75f, v = 0.95f;
  const int i = static_cast<int>(h);
  const float f = h - static_cast<float>(i);
  const float p = v * (1 - s), q = v * (1 - s * f), u = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0:
      return {Channel(v), Channel(u), Channel(p)};
    case 1:
      return {Channel(q), Channel(v), Channel(p)};
    case 2:
      return {Channel(p), Channel(v), Channel(u)};
    case 3:
      return {Channel(p), Channel(q), Channel(v)};
    case 4:
      return {Channel(u), Channel(p), Channel(v)};
    default:
      return {Channel(v), Channel(p), Channel(q)};
  }
}

}  // namespace pushgrasp::viz
