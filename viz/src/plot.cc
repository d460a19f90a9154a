#include "pushgrasp/viz/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace pushgrasp::viz {
namespace {

std::string Number(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (a != 0 && (a < 0.01 || a >= 1e5)) {
    std::snprintf(buf, sizeof(buf), "%.0e", v);
  } else if (a < 1) {
    std::snprintf(buf, sizeof(buf), "%.2f", v);
  } else if (a < 10 && v != std::floor(v)) {
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  }
  std::string s(buf);
  for (char& c : s) c = c == 'e' ? 'E' : c;
  return s;
}

// About 5 round ticks covering [lo, hi].
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * mag;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(v);
  return t;
}

// The plot area inside the image, pixels.
struct Area {
  int left, right, top, bottom;
};
Area PlotArea(const PlotParams& params) { return {80, params.width - 20, 56, params.height - 50}; }

const Rgb kGrid{210, 210, 210};

// A horizontal grid line at pixel row y, labelled left of the axis.
void DrawYTick(RgbImage& img, const Area& a, float y, const std::string& label) {
  DrawLine(img, a.left, y, a.right, y, kGrid);
  DrawText(img, a.left - 6 - TextWidth(label, 2), static_cast<int>(y) - 7, label, kBlack, 2);
}

// The two axes, the title and the axis labels.
void DrawFrame(RgbImage& img, const Area& a, const PlotParams& params) {
  DrawLine(img, a.left, a.bottom, a.right, a.bottom, kBlack, 2);
  DrawLine(img, a.left, a.top, a.left, a.bottom, kBlack, 2);
  DrawText(img, (params.width - TextWidth(params.title, 2)) / 2, 8, params.title, kBlack, 2);
  DrawText(img, (a.left + a.right - TextWidth(params.x_label, 2)) / 2, params.height - 22,
           params.x_label, kBlack, 2);
  DrawText(img, 8, a.top - 22, params.y_label, kBlack, 2);
}

}  // namespace

RgbImage RenderLinePlot(const std::vector<PlotSeries>& series, const PlotParams& params) {
  if (params.width < 200 || params.height < 150) {
    throw std::invalid_argument("plot size must be at least 200 x 150");
  }
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto ty = [&](double y) { return params.log_y ? std::log10(y) : y; };
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("plot series '" + s.name + "'");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (params.log_y && !(s.y[i] > 0)) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, ty(s.y[i])), y1 = std::max(y1, ty(s.y[i]));
    }
  }
  if (!(x1 >= x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 == x0) x0 -= 1, x1 += 1;
  if (params.log_y) {
    y0 = std::floor(y0), y1 = std::ceil(y1);
    if (y1 == y0) y1 += 1;
  } else {
    y0 = std::min(y0, 0.0);
    y1 = y1 > y0 ? y1 + 0.05 * (y1 - y0) : y0 + 1;
  }
  RgbImage img = MakeImage(params.width, params.height, kWhite);
  const Area area = PlotArea(params);
  const int left = area.left, right = area.right, top = area.top, bottom = area.bottom;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };
  std::vector<double> yt;
  if (params.log_y) {
    for (double e = y0; e <= y1; e += 1) yt.push_back(e);
  } else {
    yt = Ticks(y0, y1);
  }
  for (const double t : yt) {
    DrawYTick(img, area, static_cast<float>(py(t)), Number(params.log_y ? std::pow(10.0, t) : t));
  }
  for (const double t : Ticks(x0, x1)) {
    const float x = static_cast<float>(px(t));
    DrawLine(img, x, top, x, bottom, kGrid);
    const std::string label = Number(t);
    DrawText(img, static_cast<int>(x) - TextWidth(label, 2) / 2, bottom + 8, label, kBlack, 2);
  }
  DrawFrame(img, area, params);
  int legend_y = top + 8;
  for (const PlotSeries& s : series) {
    bool have = false;
    float lx = 0, ly = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (params.log_y && !(s.y[i] > 0)) continue;
      const float x = static_cast<float>(px(s.x[i]));
      const float y = static_cast<float>(py(ty(s.y[i])));
      if (have) DrawLine(img, lx, ly, x, y, s.colour, 2);
      FillDisc(img, x, y, 4, s.colour);
      lx = x, ly = y, have = true;
    }
    FillRect(img, right - 220, legend_y, right - 200, legend_y + 12, s.colour);
    DrawText(img, right - 192, legend_y, s.name, kBlack, 2);
    legend_y += 22;
  }
  return img;
}

RgbImage RenderBarChart(const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const PlotParams& params) {
  if (params.width < 200 || params.height < 150) {
    throw std::invalid_argument("plot size must be at least 200 x 150");
  }
  double y1 = 0.0;
  for (const BarSeries& s : series) {
    if (s.values.size() != categories.size() ||
        (!s.low.empty() && s.low.size() != categories.size()) || s.low.size() != s.high.size()) {
      throw std::invalid_argument("bar series '" + s.name + "': one value (and error bar) per " +
                                  "category needed");
    }
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      if (std::isfinite(s.values[i])) y1 = std::max(y1, s.values[i]);
      if (!s.high.empty() && std::isfinite(s.high[i])) y1 = std::max(y1, s.high[i]);
    }
  }
  y1 = y1 > 0 ? 1.08 * y1 : 1.0;
  RgbImage img = MakeImage(params.width, params.height, kWhite);
  const Area area = PlotArea(params);
  const int left = area.left, right = area.right, top = area.top, bottom = area.bottom;
  auto py = [&](double y) { return bottom - std::clamp(y / y1, 0.0, 1.0) * (bottom - top); };
  for (const double t : Ticks(0.0, y1)) DrawYTick(img, area, static_cast<float>(py(t)), Number(t));
  const int groups = std::max<int>(1, static_cast<int>(categories.size()));
  const double group_w = static_cast<double>(right - left) / groups;
  const int bars = std::max<int>(1, static_cast<int>(series.size()));
  const double bar_w = 0.8 * group_w / bars;
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double gx = left + c * group_w + 0.1 * group_w;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const BarSeries& s = series[k];
      const double v = s.values[c];
      const int x0 = static_cast<int>(gx + k * bar_w),
                x1 = static_cast<int>(gx + (k + 1) * bar_w) - 2;
      if (std::isfinite(v)) FillRect(img, x0, static_cast<int>(py(v)), x1, bottom, s.colour);
      if (!s.low.empty() && std::isfinite(s.low[c]) && std::isfinite(s.high[c])) {
        const float xm = 0.5f * (x0 + x1);
        const float ylo = static_cast<float>(py(s.low[c])), yhi = static_cast<float>(py(s.high[c]));
        DrawLine(img, xm, ylo, xm, yhi, kBlack, 2);
        DrawLine(img, xm - 5, ylo, xm + 5, ylo, kBlack, 2);
        DrawLine(img, xm - 5, yhi, xm + 5, yhi, kBlack, 2);
      }
    }
    const int cx = static_cast<int>(left + (c + 0.5) * group_w);
    const int scale = TextWidth(categories[c], 2) <= group_w - 4 ? 2 : 1;
    DrawText(img, cx - TextWidth(categories[c], scale) / 2, bottom + 8, categories[c], kBlack,
             scale);
  }
  DrawFrame(img, area, params);
  int legend_y = top + 8;
  for (const BarSeries& s : series) {
    FillRect(img, right - 220, legend_y, right - 200, legend_y + 12, s.colour);
    DrawText(img, right - 192, legend_y, s.name, kBlack, 2);
    legend_y += 22;
  }
  return img;
}

}  // namespace pushgrasp::viz
