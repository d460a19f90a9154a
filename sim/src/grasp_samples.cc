#include "pushgrasp/sim/grasp_samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "pushgrasp/core/random.h"

namespace pushgrasp::sim {

void BedGraspSampleParams::Validate() const {
  auto req = [](bool ok, const char* f, const char* w) {
    if (!ok) throw std::invalid_argument(std::string("BedGraspSampleParams.") + f + ": " + w);
  };
  req(margin_m >= 0, "margin_m", "must be >= 0");
  req(min_size_m > 0, "min_size_m", "must be > 0");
  req(max_size_m >= min_size_m, "max_size_m", "must be >= min_size_m");
  req(support >= 1, "support", "must be >= 1");
}

std::vector<FilteredHypothesis> BedGraspHypotheses(const BedParams& bed, int count,
                                                   const BedGraspSampleParams& p) {
  p.Validate();
  if (count < 0) throw std::invalid_argument("BedGraspHypotheses: count must be >= 0");
  const double hx = 0.5 * bed.length_m - p.margin_m, hy = 0.5 * bed.width_m - p.margin_m;
  if (hx < 0 || hy < 0) {
    throw std::invalid_argument("BedGraspSampleParams.margin_m: larger than half the bed");
  }
  Rng rng(p.seed);
  std::vector<FilteredHypothesis> out(static_cast<std::size_t>(count));
  for (FilteredHypothesis& f : out) {
    const double x = bed.center_x_m + rng.Uniform(-hx, hx);
    const double y = bed.center_y_m + rng.Uniform(-hy, hy);
    const double yaw = rng.Uniform(-std::numbers::pi / 2, std::numbers::pi / 2);
    const double a = rng.Uniform(p.min_size_m, p.max_size_m);
    const double b = rng.Uniform(p.min_size_m, p.max_size_m);
    const double h = rng.Uniform(p.min_size_m, p.max_size_m);
    GraspHypothesis& g = f.hypothesis;
    g.box.footprint.center = Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y));
    g.box.footprint.yaw = static_cast<float>(yaw);
    g.box.footprint.length = static_cast<float>(std::max(a, b));
    g.box.footprint.width = static_cast<float>(std::min(a, b));
    g.box.height = static_cast<float>(h);
    // The hand closes across the box width, perpendicular to its length axis.
    const Eigen::Vector3d x_G(-std::sin(yaw), std::cos(yaw), 0.0);
    const Eigen::Vector3d z_G = -Eigen::Vector3d::UnitZ();
    Eigen::Matrix3d R;
    R << x_G, z_G.cross(x_G), z_G;
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R;
    X_WG.translation() = Eigen::Vector3d(x, y, bed.surface_z_m + 0.5 * h);
    g.X_FG = X_WG.cast<float>();
    g.opening_m = g.box.footprint.width;
    f.support = p.support;
    f.cluster_size = p.support;
  }
  return out;
}

}  // namespace pushgrasp::sim
