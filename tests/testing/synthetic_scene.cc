#include "testing/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace pushgrasp::testing {
namespace {

// Portable random numbers: std::mt19937_64 is specified bit for bit, the distributions are not.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  std::size_t Index(std::size_t n) {
    const std::uint64_t limit =
        std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return static_cast<std::size_t>(x % n);
  }

  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(1.0 - Uniform01()));
    const double phi = 2.0 * std::numbers::pi * Uniform01();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

void Require(bool ok, const char* field) {
  if (!ok)
    throw std::invalid_argument(std::string("SyntheticSceneParams.") + field + " out of range");
}

void ValidateParams(const SyntheticSceneParams& p) {
  Require(p.width > 0, "width");
  Require(p.height > 0, "height");
  Require(p.hfov_rad > 0.0 && p.hfov_rad < std::numbers::pi, "hfov_rad");
  Require(p.distance_m > 0.0, "distance_m");
  Require(p.tilt_rad >= 0.0 && p.tilt_rad < 0.5 * std::numbers::pi, "tilt_rad");
  Require(p.num_objects >= 0, "num_objects");
  Require(p.min_size_m > 0.0, "min_size_m");
  Require(p.max_size_m >= p.min_size_m, "max_size_m");
  Require(p.min_gap_m >= 0.0, "min_gap_m");
  Require(p.area_m > 0.0, "area_m");
  Require(p.noise_sigma_m >= 0.0, "noise_sigma_m");
  Require(p.flying_fraction >= 0.0 && p.flying_fraction <= 1.0, "flying_fraction");
  Require(p.flying_sigma_m >= 0.0, "flying_sigma_m");
}

// Radius of a disc around the footprint centre that contains the whole footprint.
double FootprintRadius(const SyntheticObject& o) {
  const double l = o.size.x(), w = o.size.y();
  return o.kind == SyntheticObject::Kind::kBox ? 0.5 * std::hypot(l, w) : 0.5 * std::max(l, w);
}

std::vector<SyntheticObject> PlaceObjects(const SyntheticSceneParams& p,
                                          const Eigen::Vector2f& area_center_P, Rng* rng) {
  constexpr int kMaxAttempts = 100000;
  std::vector<SyntheticObject> placed;
  placed.reserve(p.num_objects);
  for (int i = 0; i < p.num_objects; ++i) {
    bool ok = false;
    for (int attempt = 0; attempt < kMaxAttempts && !ok; ++attempt) {
      SyntheticObject o;
      o.kind =
          rng->Uniform01() < 0.5 ? SyntheticObject::Kind::kBox : SyntheticObject::Kind::kEllipsoid;
      float l = static_cast<float>(rng->Uniform(p.min_size_m, p.max_size_m));
      float w = static_cast<float>(rng->Uniform(p.min_size_m, p.max_size_m));
      if (w > l) std::swap(l, w);
      const float h = static_cast<float>(rng->Uniform(p.min_size_m, p.max_size_m));
      o.size = {l, w, h};
      o.yaw = static_cast<float>(rng->Uniform(-std::numbers::pi, std::numbers::pi));
      const double half = 0.5 * p.area_m;
      o.center_P = area_center_P + Eigen::Vector2f(static_cast<float>(rng->Uniform(-half, half)),
                                                   static_cast<float>(rng->Uniform(-half, half)));
      ok = std::all_of(placed.begin(), placed.end(), [&](const SyntheticObject& q) {
        const double dist = (o.center_P - q.center_P).cast<double>().norm();
        return dist >= FootprintRadius(o) + FootprintRadius(q) + p.min_gap_m;
      });
      if (ok) placed.push_back(o);
    }
    if (!ok) {
      throw std::invalid_argument(
          "SyntheticSceneParams.num_objects: cannot place that many objects with min_gap_m in "
          "area_m");
    }
  }
  return placed;
}

// An object in the camera frame: the pose of the camera in the object frame O (origin at the
// footprint centre on the plane, x along the length, z along the plane normal) and its extents.
struct CastObject {
  SyntheticObject::Kind kind;
  Eigen::Matrix3d R_OC;
  Eigen::Vector3d p_O;  // camera origin in O
  Eigen::Vector3d size;
};

constexpr double kMiss = std::numeric_limits<double>::infinity();

double CastBox(const CastObject& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d lo(-0.5 * o.size.x(), -0.5 * o.size.y(), 0.0);
  const Eigen::Vector3d hi(0.5 * o.size.x(), 0.5 * o.size.y(), o.size.z());
  double t_near = 0.0, t_far = kMiss;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o.p_O[a] < lo[a] || o.p_O[a] > hi[a]) return kMiss;
      continue;
    }
    double t0 = (lo[a] - o.p_O[a]) / d[a];
    double t1 = (hi[a] - o.p_O[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kMiss;
  }
  return t_near > 0.0 ? t_near : kMiss;
}

double CastHalfEllipsoid(const CastObject& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d semi(0.5 * o.size.x(), 0.5 * o.size.y(), o.size.z());
  const Eigen::Vector3d ps = o.p_O.cwiseQuotient(semi);
  const Eigen::Vector3d ds = d.cwiseQuotient(semi);
  const double a = ds.squaredNorm();
  const double b = 2.0 * ps.dot(ds);
  const double c = ps.squaredNorm() - 1.0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kMiss;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  // An entry below the plane is hidden by the plane, which the ray crosses first.
  if (t <= 0.0 || o.p_O.z() + t * d.z() < 0.0) return kMiss;
  return t;
}

}  // namespace

SyntheticScene MakeSyntheticScene(const SyntheticSceneParams& params) {
  ValidateParams(params);
  Rng rng(params.seed);
  SyntheticScene scene;

  CameraIntrinsics& k = scene.intrinsics;
  k.width = params.width;
  k.height = params.height;
  k.fx = 0.5 * params.width / std::tan(0.5 * params.hfov_rad);
  k.fy = k.fx;
  k.cx = 0.5 * (params.width - 1);
  k.cy = 0.5 * (params.height - 1);

  // The normal leans from -z toward -y (up in the image), as for a camera looking down and ahead.
  const double ct = std::cos(params.tilt_rad), st = std::sin(params.tilt_rad);
  const Eigen::Vector3d n(0.0, -st, -ct);
  const double plane_d = ct * params.distance_m;
  scene.plane_C.normal = n.cast<float>();
  scene.plane_C.d = static_cast<float>(plane_d);
  scene.X_CP = PlaneFrame(scene.plane_C);

  const Eigen::Vector3f axis_point_P =
      scene.X_CP.inverse() * Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(params.distance_m));
  scene.objects =
      params.objects.empty() ? PlaceObjects(params, axis_point_P.head<2>(), &rng) : params.objects;

  const Eigen::Isometry3d X_CP = scene.X_CP.cast<double>();
  std::vector<CastObject> cast;
  cast.reserve(scene.objects.size());
  for (const SyntheticObject& o : scene.objects) {
    Eigen::Isometry3d X_PO = Eigen::Isometry3d::Identity();
    X_PO.linear() = Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X_PO.translation() << o.center_P.x(), o.center_P.y(), o.base_m;
    const Eigen::Isometry3d X_OC = (X_CP * X_PO).inverse();
    cast.push_back({o.kind, X_OC.linear(), X_OC.translation(), o.size.cast<double>()});
  }

  const int w = params.width, h = params.height;
  const std::size_t num_pixels = static_cast<std::size_t>(w) * h;
  scene.depth.width = w;
  scene.depth.height = h;
  scene.depth.depth_m.assign(num_pixels, 0.0f);
  scene.labels.assign(num_pixels, 0);
  std::vector<double> ray_norm(num_pixels);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3d dir((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      ray_norm[i] = dir.norm();
      const double nd = n.dot(dir);
      double best = nd < 0.0 ? -plane_d / nd : kMiss;
      std::uint16_t label = 0;
      for (std::size_t j = 0; j < cast.size(); ++j) {
        const Eigen::Vector3d d_O = cast[j].R_OC * dir;
        const double t = cast[j].kind == SyntheticObject::Kind::kBox
                             ? CastBox(cast[j], d_O)
                             : CastHalfEllipsoid(cast[j], d_O);
        if (t < best) {
          best = t;
          label = static_cast<std::uint16_t>(j + 1);
        }
      }
      if (best < kMiss) {
        scene.depth.depth_m[i] = static_cast<float>(best);  // dir.z() == 1: t is the depth
        scene.labels[i] = label;
      }
    }
  }

  std::vector<std::size_t> valid;
  valid.reserve(num_pixels);
  for (std::size_t i = 0; i < num_pixels; ++i) {
    float& z = scene.depth.depth_m[i];
    if (!IsValidDepth(z)) continue;
    if (params.noise_sigma_m > 0.0) z += static_cast<float>(params.noise_sigma_m * rng.Normal());
    if (IsValidDepth(z)) {
      valid.push_back(i);
    } else {
      z = 0.0f;
    }
  }

  const auto num_flying = static_cast<std::size_t>(
      std::llround(params.flying_fraction * static_cast<double>(valid.size())));
  for (std::size_t f = 0; f < num_flying; ++f) {
    std::swap(valid[f], valid[f + rng.Index(valid.size() - f)]);
    const std::size_t i = valid[f];
    float& z = scene.depth.depth_m[i];
    z += static_cast<float>(params.flying_sigma_m * rng.Normal() / ray_norm[i]);
    if (!IsValidDepth(z)) z = 0.0f;
  }

  DepthToCloud(scene.depth, scene.intrinsics, &scene.cloud_C);
  return scene;
}

}  // namespace pushgrasp::testing
