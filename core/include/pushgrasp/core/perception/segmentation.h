#pragma once
// S1: segmentation of a depth frame into object segments standing on a support plane (paper III-A).
//
// Three steps, as in the paper: statistical outlier removal, support-plane (ground) removal, and
// Euclidean clustering of what is left. Colour is never used. Two backends implement them behind
// `Segmenter`: `OrganizedSegmenter` (here, image-space, the default) and the PCL reference backend
// (`pushgrasp::reference`, the paper's own method).

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pushgrasp/core/types.h"

namespace pushgrasp {

/// Statistical outlier removal. PCL backend: PCL's StatisticalOutlierRemoval, for every valid point
/// the mean distance to its `mean_k` nearest neighbours (exact search); a point is an outlier when
/// that mean exceeds mu + stddev_mul * sigma of all the means in the frame. Organized backend: the
/// same test with the neighbours taken from the image, the `pixel_neighbours_k` nearest of the 8
/// pixel neighbours (a point with fewer valid neighbours is an outlier), optionally measured in
/// units of the pixel's depth; on small frames the `wide_window_k` nearest of the 24 in a 5x5
/// window.
struct OutlierParams {
  bool enabled = true;
  /// PCL backend: neighbours per point, >= 1. Not given by the paper; 20 is a common PCL setting.
  int mean_k = 20;
  /// Threshold in standard deviations of the mean-distance distribution, > 0.
  double stddev_mul = 1.0;
  /// Organized backend, 3x3 window: the k nearest of the 8 pixel neighbours, in [1, 8]. 4 keeps the
  /// rims of objects (at a straight depth edge 5 of the 8 neighbours lie on the same surface) and
  /// the corners of 3 cm stones, which a larger k strips.
  int pixel_neighbours_k = 4;
  /// Organized backend, 3x3 window: divide each mean distance by the pixel's depth, so that one
  /// global threshold treats near and far pixels alike (their spacing grows with depth).
  bool depth_normalized = true;
  /// Organized backend: frames with fewer pixels than this take the statistic over a 5x5 window
  /// instead: the mean distance to the `wide_window_k` nearest of the 24 pixel neighbours, not
  /// divided by the depth (PCL's statistic over about its mean_k = 20 neighbours). At 214x160 the
  /// inner faces of walls seen at a grazing angle are strips 1 to 3 pixels wide; in the 3x3 window
  /// their pixels still find 4 close neighbours along the strip, and they survive as fragments
  /// of 20 to 30 points that PCL's statistic removes (S_L raw object precision 0.494 against
  /// pcl's 0.531; 0.516 with the 5x5 window, recall up from 0.78 to 0.80). At 320x240 and above
  /// the two windows score the same, and the 5x5 one costs about 3 times as much, so the default
  /// 76800 (320x240) gives it to S_L only. 0 = never. >= 0.
  int wide_window_below_pixels = 76'800;
  /// Organized backend, 5x5 window: the k nearest of the 24 neighbours, in [1, 24]. 8 of 24 keeps
  /// the rims of objects as 4 of 8 does in the 3x3 window.
  int wide_window_k = 8;

  void Validate() const;
};

/// RANSAC estimate of the support plane, then ground removal.
struct PlaneParams {
  /// RANSAC inlier distance in metres, > 0 (PCL's SACSegmentation distance threshold).
  double distance_threshold_m = 0.01;
  /// RANSAC iterations, >= 1.
  int max_iterations = 100;
  /// Organized backend only: RANSAC runs on every `subsample_stride`-th pixel in both directions,
  /// then one pass classifies every point. >= 1.
  int subsample_stride = 4;
  /// Points at most this high above the plane (signed distance, metres) are ground and removed;
  /// points below the plane are removed too. Not given by the paper; it must exceed the noise and
  /// the gravel relief that is not a stone. >= 0.
  double ground_margin_m = 0.01;
  /// Seed of the RANSAC sampler (same seed, same plane).
  std::uint64_t seed = 1;

  void Validate() const;
};

/// Euclidean clustering of the non-ground points.
struct ClusterParams {
  /// Two points belong to one cluster when a chain of neighbours closer than this links them
  /// (metres, > 0; PCL's ClusterTolerance).
  double tolerance_m = 0.01;
  /// Clusters with fewer points are dropped (noise), >= 1. Not given by the paper. At S_M from
  /// 1.05 m the part of a 3-3.5 cm stone above the ground margin covers 12-20 pixels (20 lost
  /// such stones: single seed 3); S2's box verdict and the pipeline's persistence over frames
  /// reject the noise clusters this lets through.
  int min_points = 12;
  /// Clusters with more points are dropped, >= min_points.
  int max_points = 1'000'000;
  /// Organized backend only: clusters whose pixels' footprints facing the camera (each (z / f)^2
  /// at depth z, focal length f in pixels fitted from the cloud) add up to less than this are
  /// dropped too, m^2, >= 0 (0 = off). A limit in area treats a stone alike at any depth and
  /// resolution, where a point count does not: 1.5 cm^2 is 12 pixels at 1.15 m at S_M
  /// (320x240), 30 at 1.2 m on a 640x480 Kinect, 130 at 0.6 m at A. min_points stays the floor.
  double min_area_m2 = 1.5e-4;
  /// Organized backend only: segments that are thin strips are dropped (the rims of objects seen
  /// edge-on, mixed pixels along depth edges). A pixel is a core pixel when the pixels
  /// core_radius_m away along its row and its column (in pixels at its depth, at least 1) carry
  /// its label; a segment with a share of core pixels below min_core_share is dropped. 0 = off,
  /// in [0, 1).
  double min_core_share = 0.0;
  /// The probe distance of min_core_share, metres, > 0.
  double core_radius_m = 0.004;
  /// Organized backend only: pixels up to this many rows/columns apart are neighbour candidates,
  /// bridging small holes in the depth image, >= 1.
  int neighbour_radius_px = 1;

  void Validate() const;
};

/// Organized backend only, beyond the paper: clusters are split along concave creases, so that
/// convex objects that touch (stones in a pile, stacked boxes) become separate segments while the
/// convex edges of one object do not cut it. On the image grid: per-pixel normals from the 3D
/// gradients between neighbours of the same cluster, averaged over a box window; at each pixel, of
/// the pixel pairs straddling it at +-pair_offset_px along 4 directions, the one whose normals
/// differ most is tested with LCCP's convexity criterion and its sanity criterion (Stein et al.,
/// CVPR 2014); a pixel whose pair is not convex is a crease pixel. The crease pixels cut each
/// cluster into 4-connected pieces; pieces of at least min_piece_area_m2 are seeds, and when a
/// cluster has two or more, every other pixel of it is regrown (8-connected, breadth-first) from
/// the nearest seed. Pixel sizes are given for 640-pixel-wide images and scale with the width.
struct ConvexityParams {
  /// Off by default: it also cuts a gravel bed along its relief into pieces (docs/RESULTS.md,
  /// Segmentation). The `organized-split` backend turns it on. false: the paper's clustering only.
  bool enabled = false;
  /// Radius of the box window over which the gradients are averaged, pixels at 640 width, >= 1.
  int normal_radius_px = 3;
  /// Distance of the two pixels of a tested pair from the pixel between them, at 640 width, >= 1.
  int pair_offset_px = 4;
  /// A concave pair whose normals differ by less than this is still convex (noise), degrees, in
  /// [0, 90]. LCCP's default.
  double concavity_tolerance_deg = 10.0;
  /// LCCP's sanity criterion: a pair whose connection runs nearly along the line where the two
  /// tangent planes meet is not convex (a step, not an edge).
  bool sanity_check = true;
  /// Smallest seed piece: its pixels' footprints facing the camera add up to this area, m^2, > 0
  /// (10 cm^2: about 280 pixels at 1 m at 640x480, 70 at 320x240). Smaller pieces are regrown
  /// into their neighbours, so touching objects smaller than this are not split.
  double min_piece_area_m2 = 1e-3;
  /// After regrowing, two adjacent pieces of one cluster are joined again when their boundary is
  /// convex: it is cut into stretches (image blocks of 4 * pair_offset_px), each tested on the
  /// points and normals 3 * pair_offset_px to either side averaged over the stretch (two parallel
  /// faces are one surface only without a step between them; nearer samples let the depth noise
  /// of a far wall pass for a step), and the boundary is convex when
  /// stretches holding at least merge_min_convex_share of its samples are. Noise makes crease
  /// pixels on flat and smoothly curved faces; a crease between two objects holds along its
  /// length. Joins never unite two groups of pieces that a concave boundary separates. false: the
  /// pixel test alone decides.
  bool merge_convex_boundaries = true;
  /// Boundaries with fewer samples (pixel pairs across them) than this are left split, >= 1.
  int min_boundary_samples = 8;
  /// Share of a boundary's samples on convex stretches at which its pieces are joined, in (0, 1].
  double merge_min_convex_share = 0.6;

  void Validate() const;
};

struct SegmentationParams {
  OutlierParams outlier;
  PlaneParams plane;
  ClusterParams cluster;
  ConvexityParams convexity;

  /// Validates every sub-struct; throws std::invalid_argument naming the field
  /// ("cluster.min_points").
  void Validate() const;
};

enum class SegmentationStatus {
  kOk,             ///< a plane was found; `segments` may still be empty (nothing on the plane)
  kNoValidPoints,  ///< the frame holds no valid point (all NaN or empty)
  kNoPlane,        ///< too few points to fit a plane or no plane with enough support
};
std::string_view ToString(SegmentationStatus status);

/// One segment: a cluster of points standing on the support plane.
struct Segment {
  int id = 0;     ///< 1-based, the value of its pixels in `SegmentationResult::labels`
  int begin = 0;  ///< range [begin, end) into SegmentationResult::indices and points_P
  int end = 0;
  Eigen::Vector3f centroid_C = Eigen::Vector3f::Zero();  ///< mean of its points, camera frame
  float max_height_m = 0.0f;                             ///< highest point above the support plane
  float mean_height_m = 0.0f;                            ///< mean height above the support plane

  int num_points() const { return end - begin; }
};

/// Per-stage wall time in milliseconds, measured inside the segmenter.
struct SegmentationTiming {
  double outlier_ms = 0.0;
  double plane_ms = 0.0;
  double cluster_ms = 0.0;
  double total_ms = 0.0;
};

struct SegmentationResult {
  SegmentationStatus status = SegmentationStatus::kNoValidPoints;
  Plane plane_C;                                           ///< support plane in the camera frame
  Eigen::Isometry3f X_CP = Eigen::Isometry3f::Identity();  ///< support-plane frame, see PlaneFrame
  bool plane_given = false;  ///< true when the caller supplied the plane
  std::vector<Segment> segments;
  std::vector<std::int32_t> indices;      ///< point indices of all segments, grouped
  std::vector<Eigen::Vector3f> points_P;  ///< the same points in the plane frame P
  /// Organized input: one label per pixel (0 = none, k = segment id k), whatever the status;
  /// empty otherwise.
  std::vector<std::uint16_t> labels;
  int num_valid_points = 0;   ///< finite points in the input
  int num_outliers = 0;       ///< removed by the outlier test
  int num_ground_points = 0;  ///< removed as support plane (or below it)
  SegmentationTiming timing;

  std::span<const std::int32_t> SegmentIndices(const Segment& s) const {
    return {indices.data() + s.begin, static_cast<std::size_t>(s.num_points())};
  }
  std::span<const Eigen::Vector3f> SegmentPoints(const Segment& s) const {
    return {points_P.data() + s.begin, static_cast<std::size_t>(s.num_points())};
  }
  /// Empties the result, keeping allocated capacity.
  void Clear();
};

/// The interface of the S1 backends. A segmenter owns its work buffers, so it is not thread-safe;
/// use one per thread. Calls on frames of a fixed size allocate nothing once warmed up.
class Segmenter {
 public:
  virtual ~Segmenter() = default;
  virtual std::string_view name() const = 0;
  /// Segments cloud_C (camera frame). With `known_plane_C` the support plane is not estimated.
  /// Throws std::invalid_argument for an inconsistent cloud (size != width * height).
  virtual void Segment(const PointCloud& cloud_C, const std::optional<Plane>& known_plane_C,
                       SegmentationResult* result) = 0;
};

/// Appends one segment made of the points `indices` of cloud_C to `result`, computing its points in
/// the plane frame and its statistics. Both backends build their segments with it.
void AppendSegment(const PointCloud& cloud_C, std::span<const std::int32_t> indices,
                   SegmentationResult* result);

/// Least-squares plane through the given points (PCA), normal oriented toward the origin of their
/// frame. Returns nullopt for fewer than 3 points or degenerate (collinear) sets.
std::optional<Plane> FitPlaneLeastSquares(std::span<const Eigen::Vector3f> points);

}  // namespace pushgrasp
