#include "pushgrasp/sim/camera_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "pushgrasp/core/random.h"

namespace pushgrasp::sim {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("camera." + field + " " + what);
}

bool Prob(double p) { return p >= 0 && p <= 1; }

// Unit-variance Gaussian field correlated over a (2r+1)^2 box (border windows are clipped and
// rescaled by their own size, so the variance is 1 everywhere).
void CorrelatedField(Rng& rng, int w, int h, int r, std::vector<double>* out) {
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<double> white(n);
  for (double& x : white) x = rng.Normal();
  out->resize(n);
  if (r == 0) {
    *out = white;
    return;
  }
  std::vector<double> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0.0);
  auto S = [&](int x, int y) -> double& { return sum[static_cast<std::size_t>(y) * (w + 1) + x]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      S(x + 1, y + 1) =
          white[static_cast<std::size_t>(y) * w + x] + S(x, y + 1) + S(x + 1, y) - S(x, y);
  for (int y = 0; y < h; ++y) {
    const int y0 = std::max(0, y - r), y1 = std::min(h, y + r + 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(w, x + r + 1);
      const double s = S(x1, y1) - S(x0, y1) - S(x1, y0) + S(x0, y0);
      (*out)[static_cast<std::size_t>(y) * w + x] = s / std::sqrt((x1 - x0) * (y1 - y0));
    }
  }
}

}  // namespace

void CameraModelParams::Validate() const {
  Require(width > 0 && height > 0, "width/height", "must be > 0");
  Require(hfov_rad > 0 && hfov_rad < std::numbers::pi, "hfov_rad", "must be in (0, pi)");
  Require(fps > 0, "fps", "must be > 0");
  Require(baseline_m > 0, "baseline_m", "must be > 0");
  Require(disparity_sigma_px >= 0, "disparity_sigma_px", "must be >= 0");
  Require(disparity_step_px >= 0, "disparity_step_px", "must be >= 0");
  Require(correlation_radius_px >= 0, "correlation_radius_px", "must be >= 0");
  Require(min_range_m > 0, "min_range_m", "must be > 0");
  Require(max_range_m > min_range_m, "max_range_m", "must be > min_range_m");
  Require(edge_jump_rel > 0, "edge_jump_rel", "must be > 0");
  Require(edge_band_px >= 0, "edge_band_px", "must be >= 0");
  Require(Prob(edge_dropout), "edge_dropout", "must be in [0, 1]");
  Require(Prob(flying_prob), "flying_prob", "must be in [0, 1]");
  Require(steep_start_rad >= 0 && steep_start_rad <= std::numbers::pi / 2, "steep_start_rad",
          "must be in [0, pi/2]");
  Require(steep_max_rad >= steep_start_rad && steep_max_rad <= std::numbers::pi / 2,
          "steep_max_rad", "must be in [steep_start_rad, pi/2]");
  Require(Prob(speckle_prob), "speckle_prob", "must be in [0, 1]");
  Require(speckle_sigma_m >= 0, "speckle_sigma_m", "must be >= 0");
}

double CameraModelParams::focal_px() const { return 0.5 * width / std::tan(0.5 * hfov_rad); }

CameraIntrinsics CameraModelParams::Intrinsics() const {
  const double f = focal_px();
  return {width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
}

double CameraModelParams::DepthSigma(double z) const {
  const double sd = std::sqrt(disparity_sigma_px * disparity_sigma_px +
                              disparity_step_px * disparity_step_px / 12.0);
  return z * z * sd / (focal_px() * baseline_m);
}

std::vector<std::string> CameraPresetNames() { return {"A", "S_H", "S_M", "S_L"}; }

CameraModelParams CameraPreset(const std::string& name) {
  CameraModelParams p;
  p.name = name;
  if (name == "A") {
    p.active = true;
    p.width = 640;
    p.height = 480;
    p.hfov_rad = 2 * std::atan(320.0 / 572.0);
    p.fps = 30;
    p.baseline_m = 0.075;
    p.disparity_sigma_px = 0.08;
    p.disparity_step_px = 0.125;
    p.correlation_radius_px = 1;
    p.min_range_m = 0.35;
    p.max_range_m = 1.5;   // Carmine 1.09 is specified to 1.4 m; the bed's far corner is at 1.35 m
    p.edge_dropout = 0.6;  // projector shadows at jumps
    p.flying_prob = 0.2;
    p.speckle_prob = 0.001;
  } else if (name == "S_H" || name == "S_M" || name == "S_L") {
    const int level = name == "S_H" ? 0 : name == "S_M" ? 1 : 2;
    const int widths[] = {640, 320, 214}, heights[] = {480, 240, 160};
    const double fps[] = {3, 15, 25};
    p.width = widths[level];
    p.height = heights[level];
    p.fps = fps[level];
    p.correlation_radius_px = 3 - level;
    p.speckle_prob = 0.002 * (1 + level);
  } else {
    throw std::invalid_argument("unknown camera '" + name + "' (A, S_H, S_M, S_L)");
  }
  return p;
}

DepthImage ApplyDepthNoise(const DepthImage& exact, const CameraIntrinsics& K,
                           const CameraModelParams& model, std::uint64_t seed) {
  model.Validate();
  K.Validate();
  const int w = exact.width, h = exact.height;
  if (w != K.width || h != K.height ||
      exact.depth_m.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    throw std::invalid_argument("ApplyDepthNoise: depth image and intrinsics sizes differ");
  const std::vector<float>& z = exact.depth_m;
  auto at = [&](int u, int v) { return z[static_cast<std::size_t>(v) * w + u]; };
  auto valid = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && IsValidDepth(at(u, v));
  };

  // Jumps: a background pixel next to a nearer neighbour is in the occlusion / projector shadow of
  // the foreground (dropout band); a foreground pixel next to a farther one may fly (mixed depth).
  // A pixel next to nothing at all is a plain edge (dropout, no band).
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::uint8_t> shadow(n, 0), border(n, 0);
  std::vector<float> far(n, 0.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!valid(u, v)) continue;
      const float zc = at(u, v);
      const int du[] = {1, -1, 0, 0}, dv[] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        if (!valid(uu, vv)) {
          border[i] = 1;
          continue;
        }
        const float zn = at(uu, vv);
        if (zn < zc - model.edge_jump_rel * zc) shadow[i] = 1;
        if (zn > zc + model.edge_jump_rel * zc) far[i] = std::max(far[i], zn);
      }
    }
  }
  std::vector<std::uint8_t> band(n, 0);
  const int b = model.edge_band_px;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (border[v * w + u]) band[v * w + u] = 1;
      if (!shadow[v * w + u]) continue;
      for (int y = std::max(0, v - b); y <= std::min(h - 1, v + b); ++y)
        for (int x = std::max(0, u - b); x <= std::min(w - 1, u + b); ++x)
          if (valid(x, y) && far[y * w + x] == 0.0f) band[y * w + x] = 1;
    }
  }

  Rng rng(seed);
  std::vector<double> field;
  CorrelatedField(rng, w, h, model.correlation_radius_px, &field);
  const double fb = K.fx * model.baseline_m;
  const double cos_start = std::cos(model.steep_start_rad), cos_max = std::cos(model.steep_max_rad);

  DepthImage out;
  out.width = w;
  out.height = h;
  out.depth_m.assign(n, 0.0f);
  auto point = [&](int u, int v) {
    const double zz = at(u, v);
    return Eigen::Vector3d((u - K.cx) / K.fx * zz, (v - K.cy) / K.fy * zz, zz);
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!valid(u, v)) continue;
      double zz = at(u, v);
      // Incidence angle from the exact surface, using the smoother side in each direction.
      const Eigen::Vector3d p = point(u, v);
      auto tangent = [&](int du, int dv) -> std::optional<Eigen::Vector3d> {
        const bool a = valid(u + du, v + dv), c = valid(u - du, v - dv);
        if (a && c) {
          const double da = std::abs(at(u + du, v + dv) - zz),
                       dc = std::abs(at(u - du, v - dv) - zz);
          return da <= dc ? point(u + du, v + dv) - p : p - point(u - du, v - dv);
        }
        if (a) return point(u + du, v + dv) - p;
        if (c) return p - point(u - du, v - dv);
        return std::nullopt;
      };
      const auto tu = tangent(1, 0), tv = tangent(0, 1);
      if (tu && tv) {
        const Eigen::Vector3d nrm = tu->cross(*tv);
        if (nrm.norm() > 0) {
          const double c = std::abs(nrm.normalized().dot(p.normalized()));
          if (c < cos_start) {
            const double frac = cos_start > cos_max ? (cos_start - c) / (cos_start - cos_max) : 1.0;
            if (rng.Uniform() < frac) continue;
          }
        }
      }
      if (band[i] && rng.Uniform() < model.edge_dropout) continue;
      if (far[i] > zz && rng.Uniform() < model.flying_prob) zz += rng.Uniform() * (far[i] - zz);
      double d = fb / zz + model.disparity_sigma_px * field[i];
      if (model.disparity_step_px > 0)
        d = std::round(d / model.disparity_step_px) * model.disparity_step_px;
      if (d <= 0) continue;
      zz = fb / d;
      if (const double u_speckle = rng.Uniform(); u_speckle < model.speckle_prob) {
        if (u_speckle < 0.5 * model.speckle_prob) continue;
        zz += model.speckle_sigma_m * rng.Normal();
      }
      if (zz < model.min_range_m || zz > model.max_range_m) continue;
      out.depth_m[i] = static_cast<float>(zz);
    }
  }
  return out;
}

}  // namespace pushgrasp::sim
