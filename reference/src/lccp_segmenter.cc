#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <vector>

#include "pcl_segmenter_module.h"
#include "pushgrasp/core/point_range.h"

namespace pushgrasp::pcl_module {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// LccpSegmenter's work (pushgrasp/reference/lccp_segmenter.h documents it).
class LccpPipeline final : public Segmenter {
 public:
  LccpPipeline(const SegmentationParams& params, const LccpParams& lccp)
      : params_(params), lccp_(lccp) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  std::string_view name() const override { return "lccp"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

 private:
  SegmentationParams params_;
  LccpParams lccp_;
};

void LccpPipeline::Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                           SegmentationResult* result) {
  cloud_C.Validate();
  const Clock::time_point start = Clock::now();
  result->Clear();
  if (cloud_C.organized()) result->labels.assign(cloud_C.size(), 0);  // whatever the status

  // The valid points, densely, with their index in the input.
  pcl::PointCloud<pcl::PointXYZ>::Ptr valid(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<std::int32_t> valid_index;
  for (std::size_t i = 0; i < cloud_C.size(); ++i) {
    const Eigen::Vector3f& p = cloud_C.points[i];
    if (!IsValidPoint(p)) continue;
    valid->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    valid_index.push_back(static_cast<std::int32_t>(i));
  }
  result->num_valid_points = static_cast<int>(valid_index.size());
  if (valid_index.empty()) {
    result->status = SegmentationStatus::kNoValidPoints;
    result->timing.total_ms = MsSince(start);
    return;
  }

  Clock::time_point t = Clock::now();
  if (known_plane_C) {
    result->plane_C = *known_plane_C;
    result->plane_given = true;
  } else {
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    if (valid->size() >= 3) {
      pcl::SACSegmentation<pcl::PointXYZ> sac;
      sac.setModelType(pcl::SACMODEL_PLANE);
      sac.setMethodType(pcl::SAC_RANSAC);
      sac.setDistanceThreshold(params_.plane.distance_threshold_m);
      sac.setMaxIterations(params_.plane.max_iterations);
      sac.setOptimizeCoefficients(false);
      sac.setInputCloud(valid);
      sac.segment(inliers, coefficients);
    }
    if (inliers.indices.size() < 3 || coefficients.values.size() != 4) {
      result->status = SegmentationStatus::kNoPlane;
      result->timing.plane_ms = MsSince(t);
      result->timing.total_ms = MsSince(start);
      return;
    }
    Plane plane;
    plane.normal =
        Eigen::Vector3f(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    plane.d = coefficients.values[3];
    const float norm = plane.normal.norm();
    plane.normal /= norm;
    plane.d /= norm;
    if (plane.d < 0.0f) {
      plane.normal = -plane.normal;
      plane.d = -plane.d;
    }
    std::vector<Eigen::Vector3f> inlier_points;
    inlier_points.reserve(inliers.indices.size());
    for (const pcl::index_t i : inliers.indices)
      inlier_points.push_back((*valid)[i].getVector3fMap());
    result->plane_C = FitPlaneLeastSquares(inlier_points).value_or(plane);
  }
  result->X_CP = PlaneFrame(result->plane_C);

  const auto margin = static_cast<float>(params_.plane.ground_margin_m);
  pcl::PointCloud<pcl::PointXYZ>::Ptr above(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<std::int32_t> above_index;
  for (std::size_t k = 0; k < valid->size(); ++k) {
    const Eigen::Vector3f p = (*valid)[k].getVector3fMap();
    if (result->plane_C.SignedDistance(p) > margin) {
      above->push_back((*valid)[k]);
      above_index.push_back(valid_index[k]);
    }
  }
  result->num_ground_points = result->num_valid_points - static_cast<int>(above_index.size());
  result->timing.plane_ms = MsSince(t);
  result->status = SegmentationStatus::kOk;

  t = Clock::now();
  std::vector<std::vector<std::int32_t>> segments;
  if (!above->empty()) {
    pcl::SupervoxelClustering<pcl::PointXYZ> super(static_cast<float>(lccp_.voxel_resolution_m),
                                                   static_cast<float>(lccp_.seed_resolution_m));
    super.setUseSingleCameraTransform(false);
    super.setInputCloud(above);
    super.setColorImportance(0.0f);
    super.setSpatialImportance(static_cast<float>(lccp_.spatial_importance));
    super.setNormalImportance(static_cast<float>(lccp_.normal_importance));
    std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> supervoxels;
    super.extract(supervoxels);
    std::multimap<std::uint32_t, std::uint32_t> adjacency;
    super.getSupervoxelAdjacency(adjacency);

    pcl::LCCPSegmentation<pcl::PointXYZ> lccp;
    lccp.setConcavityToleranceThreshold(static_cast<float>(lccp_.concavity_tolerance_deg));
    lccp.setSanityCheck(lccp_.sanity_check);
    lccp.setSmoothnessCheck(true, static_cast<float>(lccp_.voxel_resolution_m),
                            static_cast<float>(lccp_.seed_resolution_m),
                            static_cast<float>(lccp_.smoothness_threshold));
    lccp.setKFactor(static_cast<std::uint32_t>(lccp_.k_factor));
    lccp.setMinSegmentSize(static_cast<std::uint32_t>(lccp_.min_segment_supervoxels));
    lccp.setInputSupervoxels(supervoxels, adjacency);
    lccp.segment();
    // The labelled cloud keeps the input's point order: point k is above_index[k].
    pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
    lccp.relabelCloud(*labelled);
    std::map<std::uint32_t, std::vector<std::int32_t>> by_label;
    for (std::size_t k = 0; k < labelled->size(); ++k) {
      const std::uint32_t label = (*labelled)[k].label;
      if (label != 0) by_label[label].push_back(above_index[k]);
    }
    for (auto& [label, indices] : by_label) {
      const auto n = static_cast<int>(indices.size());
      if (n < params_.cluster.min_points || n > params_.cluster.max_points) continue;
      segments.push_back(std::move(indices));  // ascending: above_index is
    }
  }
  std::sort(segments.begin(), segments.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  for (const std::vector<std::int32_t>& s : segments) AppendSegment(cloud_C, s, result);
  if (cloud_C.organized()) {
    for (const pushgrasp::Segment& s : result->segments) {
      for (const std::int32_t i : result->SegmentIndices(s)) {
        result->labels[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(s.id);
      }
    }
  }
  result->timing.cluster_ms = MsSince(t);
  result->timing.total_ms = MsSince(start);
}

}  // namespace

std::unique_ptr<Segmenter> MakeLccpPipeline(const SegmentationParams& params,
                                            const LccpParams& lccp) {
  return std::make_unique<LccpPipeline>(params, lccp);
}

}  // namespace pushgrasp::pcl_module
