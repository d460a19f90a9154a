#include "pushgrasp/core/perception/segmentation.h"

#include <Eigen/Eigenvalues>

#include "../check.h"

namespace pushgrasp {

using detail::Check;
using detail::Finite;

void OutlierParams::Validate() const {
  Check(mean_k >= 1, "mean_k", "must be >= 1", mean_k);
  Check(Finite(stddev_mul) && stddev_mul > 0, "stddev_mul", "must be finite and > 0", stddev_mul);
  Check(pixel_neighbours_k >= 1 && pixel_neighbours_k <= 8, "pixel_neighbours_k",
        "must be in [1, 8]", pixel_neighbours_k);
  Check(wide_window_below_pixels >= 0, "wide_window_below_pixels", "must be >= 0",
        wide_window_below_pixels);
  Check(wide_window_k >= 1 && wide_window_k <= 24, "wide_window_k", "must be in [1, 24]",
        wide_window_k);
}

void PlaneParams::Validate() const {
  Check(Finite(distance_threshold_m) && distance_threshold_m > 0, "distance_threshold_m",
        "must be finite and > 0", distance_threshold_m);
  Check(max_iterations >= 1, "max_iterations", "must be >= 1", max_iterations);
  Check(subsample_stride >= 1, "subsample_stride", "must be >= 1", subsample_stride);
  Check(Finite(ground_margin_m) && ground_margin_m >= 0, "ground_margin_m",
        "must be finite and >= 0", ground_margin_m);
}

void ClusterParams::Validate() const {
  Check(Finite(tolerance_m) && tolerance_m > 0, "tolerance_m", "must be finite and > 0",
        tolerance_m);
  Check(min_points >= 1, "min_points", "must be >= 1", min_points);
  Check(max_points >= min_points, "max_points", "must be >= min_points", max_points);
  Check(Finite(min_area_m2) && min_area_m2 >= 0, "min_area_m2", "must be finite and >= 0",
        min_area_m2);
  Check(min_core_share >= 0 && min_core_share < 1, "min_core_share", "must be in [0, 1)",
        min_core_share);
  Check(Finite(core_radius_m) && core_radius_m > 0, "core_radius_m", "must be finite and > 0",
        core_radius_m);
  Check(neighbour_radius_px >= 1 && neighbour_radius_px <= 4, "neighbour_radius_px",
        "must be in [1, 4]", neighbour_radius_px);
}

void ConvexityParams::Validate() const {
  Check(normal_radius_px >= 1, "normal_radius_px", "must be >= 1", normal_radius_px);
  Check(pair_offset_px >= 1, "pair_offset_px", "must be >= 1", pair_offset_px);
  Check(concavity_tolerance_deg >= 0 && concavity_tolerance_deg <= 90, "concavity_tolerance_deg",
        "must be in [0, 90]", concavity_tolerance_deg);
  Check(Finite(min_piece_area_m2) && min_piece_area_m2 > 0, "min_piece_area_m2",
        "must be finite and > 0", min_piece_area_m2);
  Check(min_boundary_samples >= 1, "min_boundary_samples", "must be >= 1", min_boundary_samples);
  Check(merge_min_convex_share > 0 && merge_min_convex_share <= 1, "merge_min_convex_share",
        "must be in (0, 1]", merge_min_convex_share);
}

void SegmentationParams::Validate() const {
  detail::WithPrefix("outlier.", [&] { outlier.Validate(); });
  detail::WithPrefix("plane.", [&] { plane.Validate(); });
  detail::WithPrefix("cluster.", [&] { cluster.Validate(); });
  detail::WithPrefix("convexity.", [&] { convexity.Validate(); });
}

std::string_view ToString(SegmentationStatus status) {
  switch (status) {
    case SegmentationStatus::kOk:
      return "ok";
    case SegmentationStatus::kNoValidPoints:
      return "no_valid_points";
    case SegmentationStatus::kNoPlane:
      return "no_plane";
  }
  return "unknown";
}

void SegmentationResult::Clear() {
  status = SegmentationStatus::kNoValidPoints;
  plane_C = Plane{};
  X_CP = Eigen::Isometry3f::Identity();
  plane_given = false;
  segments.clear();
  indices.clear();
  points_P.clear();
  labels.clear();
  num_valid_points = num_outliers = num_ground_points = 0;
  timing = SegmentationTiming{};
}

void AppendSegment(const PointCloud& cloud_C, std::span<const std::int32_t> indices,
                   SegmentationResult* result) {
  Segment s;
  s.id = static_cast<int>(result->segments.size()) + 1;
  s.begin = static_cast<int>(result->indices.size());
  const Eigen::Isometry3f X_PC = result->X_CP.inverse();
  Eigen::Vector3d sum_C = Eigen::Vector3d::Zero();
  double sum_h = 0.0;
  float max_h = 0.0f;
  for (const std::int32_t i : indices) {
    const Eigen::Vector3f& p_C = cloud_C.points[static_cast<std::size_t>(i)];
    const Eigen::Vector3f p_P = X_PC * p_C;
    result->indices.push_back(i);
    result->points_P.push_back(p_P);
    sum_C += p_C.cast<double>();
    sum_h += p_P.z();
    max_h = std::max(max_h, p_P.z());
  }
  s.end = static_cast<int>(result->indices.size());
  const double n = std::max<std::size_t>(indices.size(), 1);
  s.centroid_C = (sum_C / n).cast<float>();
  s.mean_height_m = static_cast<float>(sum_h / n);
  s.max_height_m = max_h;
  result->segments.push_back(s);
}

std::optional<Plane> FitPlaneLeastSquares(std::span<const Eigen::Vector3f> points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov.noalias() += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (!(ev(1) > 1e-12 * std::max(ev(2), 1e-30))) return std::nullopt;
  Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  double d = -n.dot(mean);
  if (d < 0) {
    n = -n;
    d = -d;
  }
  Plane plane;
  plane.normal = n.cast<float>();
  plane.d = static_cast<float>(d);
  return plane;
}

}  // namespace pushgrasp
