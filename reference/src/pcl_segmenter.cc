#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "pcl_segmenter_module.h"
#include "pushgrasp/core/point_range.h"

namespace pushgrasp::pcl_module {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

static_assert(std::is_same_v<pcl::index_t, std::int32_t>,
              "segment indices are int32 pixel indices");

// PclSegmenter's work (pushgrasp/reference/pcl_segmenter.h documents it).
class PclPipeline final : public Segmenter {
 public:
  explicit PclPipeline(const SegmentationParams& params) : params_(params) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  std::string_view name() const override { return "pcl"; }
  void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
               SegmentationResult* result) override;

 private:
  // Work buffers, reused across frames.
  struct Buffers {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
    pcl::IndicesPtr valid{new pcl::Indices};
    pcl::IndicesPtr kept{new pcl::Indices};
    pcl::IndicesPtr above{new pcl::Indices};
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    std::vector<pcl::PointIndices> clusters;
    std::vector<Eigen::Vector3f> inlier_points;
  };
  SegmentationParams params_;
  Buffers buffers_;
};

void PclPipeline::Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                          SegmentationResult* result) {
  cloud_C.Validate();
  const Clock::time_point start = Clock::now();
  result->Clear();
  Buffers& m = buffers_;

  // Organized clouds keep their pixel layout, so PCL's indices are pixel indices throughout.
  pcl::PointCloud<pcl::PointXYZ>& cloud = *m.cloud;
  cloud.resize(cloud_C.size());
  cloud.width = static_cast<std::uint32_t>(cloud_C.width);
  cloud.height = static_cast<std::uint32_t>(cloud_C.height);
  cloud.is_dense = false;
  m.valid->clear();
  // Points out of range (IsValidPoint) go to PCL as NaN: its filters skip NaN, but huge finite
  // values overflow the k-d tree's bounding box and abort it.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud_C.size(); ++i) {
    const Eigen::Vector3f& p = cloud_C.points[i];
    const bool valid = IsValidPoint(p);
    cloud[i].getVector3fMap() = valid ? p : Eigen::Vector3f::Constant(nan);
    if (valid) m.valid->push_back(static_cast<pcl::index_t>(i));
  }
  result->num_valid_points = static_cast<int>(m.valid->size());
  if (cloud_C.organized()) result->labels.assign(cloud_C.size(), 0);  // whatever the status
  if (m.valid->empty()) {
    result->status = SegmentationStatus::kNoValidPoints;
    result->timing.total_ms = MsSince(start);
    return;
  }

  Clock::time_point t = Clock::now();
  // PCL's filter reads past its neighbour arrays when fewer than mean_k + 1 points exist.
  if (params_.outlier.enabled &&
      m.valid->size() > static_cast<std::size_t>(params_.outlier.mean_k)) {
    // A fresh filter per call: PCL picks its neighbour search (organized or kd-tree) once.
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(m.cloud);
    sor.setMeanK(params_.outlier.mean_k);
    sor.setStddevMulThresh(params_.outlier.stddev_mul);
    sor.filter(*m.kept);  // indices into the input cloud: pixel indices when organized
    std::erase_if(*m.kept, [&](pcl::index_t i) { return !IsValidPoint(cloud_C.points[i]); });
  } else {
    *m.kept = *m.valid;
  }
  result->num_outliers = static_cast<int>(m.valid->size() - m.kept->size());
  result->timing.outlier_ms = MsSince(t);

  t = Clock::now();
  if (known_plane_C) {
    result->plane_C = *known_plane_C;
    result->plane_given = true;
  } else {
    if (m.kept->size() < 3) {
      result->status = SegmentationStatus::kNoPlane;
      result->timing.plane_ms = MsSince(t);
      result->timing.total_ms = MsSince(start);
      return;
    }
    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(params_.plane.distance_threshold_m);
    sac.setMaxIterations(params_.plane.max_iterations);
    sac.setOptimizeCoefficients(false);
    sac.setInputCloud(m.cloud);
    sac.setIndices(m.kept);
    sac.segment(m.inliers, m.coefficients);
    if (m.inliers.indices.size() < 3 || m.coefficients.values.size() != 4) {
      result->status = SegmentationStatus::kNoPlane;
      result->timing.plane_ms = MsSince(t);
      result->timing.total_ms = MsSince(start);
      return;
    }
    Plane plane;
    plane.normal = Eigen::Vector3f(m.coefficients.values[0], m.coefficients.values[1],
                                   m.coefficients.values[2]);
    plane.d = m.coefficients.values[3];
    const float norm = plane.normal.norm();
    plane.normal /= norm;
    plane.d /= norm;
    if (plane.d < 0.0f) {
      plane.normal = -plane.normal;
      plane.d = -plane.d;
    }
    m.inlier_points.clear();
    for (const pcl::index_t i : m.inliers.indices) m.inlier_points.push_back(cloud_C.points[i]);
    result->plane_C = FitPlaneLeastSquares(m.inlier_points).value_or(plane);
  }
  result->X_CP = PlaneFrame(result->plane_C);

  const auto margin = static_cast<float>(params_.plane.ground_margin_m);
  m.above->clear();
  for (const pcl::index_t i : *m.kept) {
    if (result->plane_C.SignedDistance(cloud_C.points[i]) > margin) m.above->push_back(i);
  }
  result->num_ground_points = static_cast<int>(m.kept->size() - m.above->size());
  result->timing.plane_ms = MsSince(t);

  t = Clock::now();
  m.clusters.clear();
  if (!m.above->empty()) {
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>(false)));
    ec.setClusterTolerance(params_.cluster.tolerance_m);
    ec.setMinClusterSize(params_.cluster.min_points);
    ec.setMaxClusterSize(params_.cluster.max_points);
    ec.setInputCloud(m.cloud);
    ec.setIndices(m.above);
    ec.extract(m.clusters);
  }
  for (pcl::PointIndices& c : m.clusters) std::sort(c.indices.begin(), c.indices.end());
  std::sort(m.clusters.begin(), m.clusters.end(),
            [](const pcl::PointIndices& a, const pcl::PointIndices& b) {
              return a.indices.front() < b.indices.front();
            });
  for (const pcl::PointIndices& c : m.clusters) AppendSegment(cloud_C, c.indices, result);
  if (cloud_C.organized()) {
    for (const pushgrasp::Segment& s : result->segments) {
      for (const std::int32_t i : result->SegmentIndices(s)) {
        result->labels[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(s.id);
      }
    }
  }
  result->timing.cluster_ms = MsSince(t);
  result->status = SegmentationStatus::kOk;
  result->timing.total_ms = MsSince(start);
}

}  // namespace

std::unique_ptr<Segmenter> MakePclPipeline(const SegmentationParams& params) {
  return std::make_unique<PclPipeline>(params);
}

}  // namespace pushgrasp::pcl_module

extern "C" const pushgrasp::pcl_module::Table* pushgrasp_reference_pcl_module() {
  namespace m = pushgrasp::pcl_module;
  static const m::Table table{m::kAbiVersion, &m::MakePclPipeline, &m::MakeLccpPipeline};
  return &table;
}
