#pragma once
// S2: grasp hypotheses from segments (paper III-B).
//
// Per segment: project its points onto the support plane, take the minimum-area oriented rectangle,
// extrude it by the segment's height to a box standing on the plane; trim `trim_fraction` of the
// points from each end of each box axis and fit the box again; keep it when the hand can enclose it
// and emit 6D grasp poses at the box centre with axes parallel to the plane.

#include <string_view>
#include <vector>

#include "pushgrasp/core/grasp/box_fit.h"
#include "pushgrasp/core/perception/segmentation.h"

namespace pushgrasp {

/// What the hand can enclose. The paper gives no numbers for ARMAR-6's hand; these fit a hand that
/// takes the paper's 3–8 cm stones with its fully opened preshape.
struct HandParams {
  /// Widest object extent across the closing direction the open hand encloses, metres, > 0.
  double max_opening_m = 0.10;
  /// Narrower extents are not graspable (noise or flat debris), metres, >= 0. The box spans the
  /// centres of the points above the ground margin, so it is narrower than the stone: at S_M from
  /// 1.05 m the visible tops of 3-4.7 cm stones lying 2 cm proud of the gravel measure 12-15 mm,
  /// and a flat 3.6 cm stone standing on edge 8-12 mm (pile seed 4). Pile seeds 1-8 collected
  /// 39 of 40 stones with 8 mm (all five in 7 of 8), 38 with 12 mm (6 of 8).
  double min_width_m = 0.008;
  /// Objects lower than this above the plane cannot be swept up, metres, >= 0.
  double min_height_m = 0.012;
  /// Objects taller than this do not fit the hand, metres, > min_height_m.
  double max_height_m = 0.12;
  /// Longest extent along the fingers' sweep, metres, >= max_opening_m. Longer segments are too
  /// large to grasp (S5 case 2 pushes them).
  double max_length_m = 0.14;

  void Validate() const;
};

struct GraspParams {
  /// The paper's alpha: fraction of the points trimmed from each end of each box axis before the
  /// box is fitted again, in [0, 0.5). The top end of the height axis is trimmed too (the bottom
  /// is the plane).
  double trim_fraction = 0.05;
  /// Segments with fewer points give no box, >= 3.
  int min_points = 10;
  /// Emit a second hypothesis, closing across the box length, when the hand can take it that way.
  bool both_orientations = true;
  /// When even the footprint's diagonal fits the hand's opening, any yaw grasps the box, and the
  /// box's own yaw (from a hull of a few dozen noisy points on a small stone) jitters by tenths of
  /// a radian between frames, far beyond the temporal filter's eps_A. Then emit the canonical yaw
  /// instead: closing along the support-plane frame's x axis (and y for the second orientation),
  /// stable from frame to frame. Not in the paper.
  bool canonical_yaw_when_free = true;
  HandParams hand;

  void Validate() const;
};

/// Why a segment's box gives no grasp.
enum class BoxVerdict {
  kGraspable,
  kTooFewPoints,
  kTooWide,  ///< wider than max_opening_m or longer than max_length_m: "too large to grasp"
  kTooTall,
  kTooSmall,  ///< narrower than min_width_m or lower than min_height_m
};
std::string_view ToString(BoxVerdict verdict);

/// A segment's boxes, before and after trimming.
struct SegmentBox {
  int segment_id = 0;
  OrientedBox raw;      ///< all points
  OrientedBox trimmed;  ///< after trimming; the one hypotheses come from
  BoxVerdict verdict = BoxVerdict::kTooFewPoints;
};

/// A grasp hypothesis: the pose of the grasp frame G at a box centre. G's z axis is the approach
/// direction (minus the plane normal, into the plane), its x axis the direction the hand closes
/// across, y = z × x. Poses are in the frame F of the input cloud (camera frame C unless the
/// caller transformed them; see TransformHypothesis).
struct GraspHypothesis {
  int segment_id = 0;
  OrientedBox box;  ///< trimmed box in the plane frame P
  Eigen::Isometry3f X_FG = Eigen::Isometry3f::Identity();
  float opening_m = 0.0f;  ///< box extent along G's x axis
  /// Angle between the closing direction (G's x axis) and the footprint's width axis, in
  /// [0, pi/2] rad: 0 closes across the footprint's short side.
  float closing_to_width_rad = 0.0f;
};

struct GraspTiming {
  double total_ms = 0.0;
};

struct GraspResult {
  std::vector<SegmentBox> boxes;  ///< one per segment, in segment order
  std::vector<GraspHypothesis> hypotheses;
  GraspTiming timing;
};

/// Reusable buffers of GenerateHypotheses (hull, projected and trimmed points).
struct GraspWorkspace {
  std::vector<Eigen::Vector2f> projected;
  std::vector<Eigen::Vector2f> hull;
  std::vector<float> u, v, h;
  std::vector<int> bins;
  std::vector<Eigen::Vector3f> kept;
};

/// Fits the box of one segment's points (in the plane frame), trimming as `params` says.
SegmentBox FitSegmentBox(int segment_id, std::span<const Eigen::Vector3f> points_P,
                         const GraspParams& params, GraspWorkspace* ws);

/// S2 over all segments of a segmentation. Reuses `result` and `ws` storage.
void GenerateHypotheses(const SegmentationResult& segmentation, const GraspParams& params,
                        GraspWorkspace* ws, GraspResult* result);

/// Expresses a hypothesis given in frame F in frame A: X_AG = X_AF * X_FG.
GraspHypothesis TransformHypothesis(const Eigen::Isometry3f& X_AF, const GraspHypothesis& g);

}  // namespace pushgrasp
