#include "pushgrasp/viz/overview.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "pushgrasp/viz/draw.h"

namespace pushgrasp::viz {
namespace {

using Projector = std::function<Eigen::Vector2f(const Eigen::Vector3f& p_C)>;

constexpr int kLegendHeight = 22;

// The 2nd and 98th percentile of the valid depths (robust to flying pixels).
std::pair<float, float> DepthRange(const PointCloud& cloud) {
  std::vector<float> z;
  for (std::size_t i = 0; i < cloud.size(); i += 7) {
    if (std::isfinite(cloud.points[i].z())) z.push_back(cloud.points[i].z());
  }
  if (z.empty()) return {0.0f, 1.0f};
  std::sort(z.begin(), z.end());
  const float lo = z[z.size() * 2 / 100], hi = z[z.size() * 98 / 100];
  return {lo, std::max(hi, lo + 1e-3f)};
}

Rgb Shade(float t) {
  const auto g = static_cast<std::uint8_t>(std::clamp(70.0f + 150.0f * (1.0f - t), 0.0f, 255.0f));
  return {g, g, g};
}

void DrawBox(RgbImage& img, const Projector& project, const Eigen::Isometry3f& X_CP,
             const OrientedBox& box, Rgb colour, int thickness) {
  const Rectangle2& r = box.footprint;
  const Eigen::Vector2f a(std::cos(r.yaw), std::sin(r.yaw)), b(-a.y(), a.x());
  Eigen::Vector2f px[8];
  for (int k = 0; k < 8; ++k) {
    const float su = (k & 1) ? 0.5f : -0.5f;
    const float sv = (k & 2) ? 0.5f : -0.5f;
    const Eigen::Vector2f xy = r.center + su * r.length * a + sv * r.width * b;
    px[k] = project(X_CP * Eigen::Vector3f(xy.x(), xy.y(), (k & 4) ? box.height : 0.0f));
  }
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}, {4, 5}, {5, 7},
                                        {7, 6}, {6, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    DrawLine(img, px[e[0]].x(), px[e[0]].y(), px[e[1]].x(), px[e[1]].y(), colour, thickness);
  }
}

void DrawGrasp(RgbImage& img, const Projector& project, const GraspHypothesis& g, Rgb colour,
               int thickness) {
  const Eigen::Vector3f c = g.X_FG.translation();
  const Eigen::Vector3f top = c - 0.5f * g.box.height * g.X_FG.linear().col(2);
  const Eigen::Vector3f half = 0.5f * g.opening_m * g.X_FG.linear().col(0);
  const Eigen::Vector2f p0 = project(top - half), p1 = project(top + half), pc = project(top);
  DrawLine(img, p0.x(), p0.y(), p1.x(), p1.y(), colour, thickness);
  FillDisc(img, p0.x(), p0.y(), 1.5f + thickness, colour);
  FillDisc(img, p1.x(), p1.y(), 1.5f + thickness, colour);
  FillDisc(img, pc.x(), pc.y(), 1.0f + thickness, kWhite);
}

}  // namespace

RgbImage RenderOverview(const OverviewInput& in) {
  if (!in.cloud_C || !in.segmentation) {
    throw std::invalid_argument("RenderOverview needs a cloud and a segmentation");
  }
  const PointCloud& cloud = *in.cloud_C;
  const SegmentationResult& seg = *in.segmentation;
  RgbImage img;
  Projector project;
  if (cloud.organized()) {
    if (!in.intrinsics) throw std::invalid_argument("RenderOverview needs intrinsics for images");
    const CameraIntrinsics K = *in.intrinsics;
    // About 640 pixels wide, a whole number of picture pixels a cloud pixel, unless that makes a
    // side longer than kMaxOverviewSide: then the cloud is sampled at the largest scale that fits.
    double scale = std::max(1.0, std::round(640.0 / cloud.width));
    scale = std::min(
        {scale, double{kMaxOverviewSide} / cloud.width, double{kMaxOverviewSide} / cloud.height});
    const int width = std::max(1, static_cast<int>(std::floor(cloud.width * scale)));
    const int height = std::max(1, static_cast<int>(std::floor(cloud.height * scale)));
    img = MakeImage(width, height + kLegendHeight, {20, 20, 30});
    project = [K, scale](const Eigen::Vector3f& p) -> Eigen::Vector2f {
      return {static_cast<float>(scale * (K.fx * p.x() / p.z() + K.cx) + 0.5 * (scale - 1)),
              static_cast<float>(scale * (K.fy * p.y() / p.z() + K.cy) + 0.5 * (scale - 1))};
    };
    const auto [z_lo, z_hi] = DepthRange(cloud);
    // Each picture pixel shows the cloud pixel under its centre.
    for (int y = 0; y < height; ++y) {
      const int v = std::min(cloud.height - 1, static_cast<int>((y + 0.5) / scale));
      for (int x = 0; x < width; ++x) {
        const int u = std::min(cloud.width - 1, static_cast<int>((x + 0.5) / scale));
        const std::size_t i = static_cast<std::size_t>(v) * cloud.width + u;
        const float z = cloud.points[i].z();
        if (!std::isfinite(z)) continue;
        Rgb c = Shade((z - z_lo) / (z_hi - z_lo));
        const int label = seg.labels.empty() ? 0 : seg.labels[i];
        if (label > 0) {
          const Rgb lc = LabelColour(label);
          for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((lc[k] * 3 + c[k]) / 4);
        }
        SetPixel(img, x, y, c);
      }
    }
  } else {
    // Top view onto the support plane, x of P to the right, y of P up.
    const Eigen::Isometry3f X_PC = seg.X_CP.inverse();
    Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
    for (const auto& p : cloud.points) {
      if (!p.allFinite()) continue;
      const Eigen::Vector2f q = (X_PC * p).head<2>();
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector2f::Zero();
    const float span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-3f});
    const float s = 600.0f / span;
    const int w = static_cast<int>((hi.x() - lo.x()) * s) + 40;
    const int h = static_cast<int>((hi.y() - lo.y()) * s) + 40;
    img = MakeImage(w, h + kLegendHeight, {20, 20, 30});
    project = [X_PC, lo, hi, s](const Eigen::Vector3f& p_C) -> Eigen::Vector2f {
      const Eigen::Vector3f q = X_PC * p_C;
      return {20.0f + (q.x() - lo.x()) * s, 20.0f + (hi.y() - q.y()) * s};
    };
    std::vector<int> label(cloud.size(), 0);
    for (const Segment& sgm : seg.segments) {
      for (std::int32_t i : seg.SegmentIndices(sgm)) label[static_cast<std::size_t>(i)] = sgm.id;
    }
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.points[i].allFinite()) continue;
      const Eigen::Vector2f q = project(cloud.points[i]);
      const float height = seg.plane_C.SignedDistance(cloud.points[i]);
      const Rgb c = label[i] > 0 ? LabelColour(label[i]) : Shade(0.5f - 5.0f * height);
      SetPixel(img, static_cast<int>(q.x()), static_cast<int>(q.y()), c);
    }
  }

  int graspable = 0;
  if (in.grasps) {
    for (const SegmentBox& b : in.grasps->boxes) {
      if (b.verdict == BoxVerdict::kTooFewPoints) continue;
      const bool ok = b.verdict == BoxVerdict::kGraspable;
      graspable += ok;
      DrawBox(img, project, seg.X_CP, b.trimmed, ok ? kGreen : kRed,
              b.verdict == BoxVerdict::kTooSmall ? 1 : 2);
      if (b.verdict == BoxVerdict::kTooSmall) continue;  // noise specks: outline only
      const Eigen::Vector3f top_C =
          seg.X_CP * (b.trimmed.center_P() + Eigen::Vector3f(0, 0, 0.5f * b.trimmed.height));
      const Eigen::Vector2f t = project(top_C);
      std::string text = "#" + std::to_string(b.segment_id);
      if (!ok) text += " " + std::string(ToString(b.verdict));
      const int tx = static_cast<int>(t.x()) + 8, ty = static_cast<int>(t.y()) - 16;
      FillRect(img, tx - 2, ty - 2, tx + TextWidth(text) + 2, ty + 9, kBlack, 0.6f);
      DrawText(img, tx, ty, text, ok ? kGreen : kRed);
    }
    for (const GraspHypothesis& g : in.grasps->hypotheses) DrawGrasp(img, project, g, kBlue, 1);
  }
  for (const FilteredHypothesis& f : in.filtered) DrawGrasp(img, project, f.hypothesis, kYellow, 3);
  std::string action;
  if (in.decision) {
    const Decision& d = *in.decision;
    const Eigen::Isometry3f X_CW = in.X_WC.inverse().cast<float>();
    for (std::size_t i = 0; i < d.selection.candidates.size(); ++i) {
      const Candidate& c = d.selection.candidates[i];
      const GraspHypothesis g = TransformHypothesis(X_CW, c.hypothesis.hypothesis);
      const bool chosen = static_cast<int>(i) == d.selection.chosen;
      DrawGrasp(img, project, g,
                chosen                                     ? kWhite
                : c.status == CandidateStatus::kExecutable ? kGreen
                                                           : kRed,
                chosen ? 4 : 2);
    }
    if (d.type == ActionType::kPush) {
      const Eigen::Vector2f a = project(X_CW * d.push.start_W.cast<float>());
      const Eigen::Vector2f b = project(X_CW * d.push.end_W.cast<float>());
      DrawLine(img, a.x(), a.y(), b.x(), b.y(), kYellow, 4);
      const Eigen::Vector2f dir = (b - a).normalized(), side(-dir.y(), dir.x());
      for (const float s : {-1.0f, 1.0f}) {
        const Eigen::Vector2f tip = b - 14.0f * dir + s * 8.0f * side;
        DrawLine(img, b.x(), b.y(), tip.x(), tip.y(), kYellow, 4);
      }
    }
    action = std::string(ToString(d.type));
    if (d.type == ActionType::kPush) action += " " + std::string(ToString(d.push.kind));
    if (d.type == ActionType::kStop) action += " " + std::string(ToString(d.stop));
  }

  const int y0 = img.height - kLegendHeight;
  FillRect(img, 0, y0, img.width, img.height, kBlack);
  std::string legend = std::to_string(seg.segments.size()) + " SEGMENTS  " +
                       std::to_string(graspable) + " GRASPABLE  " +
                       std::to_string(in.grasps ? in.grasps->hypotheses.size() : 0) + " GRASPS";
  if (!in.filtered.empty()) legend += "  " + std::to_string(in.filtered.size()) + " FILTERED";
  if (!action.empty()) legend += "  " + action;
  const int scale = TextWidth(legend, 2) <= img.width - 12 ? 2 : 1;
  DrawText(img, 6, y0 + 4, legend, kWhite, scale);
  return img;
}

}  // namespace pushgrasp::viz
