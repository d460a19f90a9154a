#include "concave_split.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pushgrasp::detail {
namespace {

// Angle between two vectors in degrees (0 for a zero vector).
float AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float n = a.norm() * b.norm();
  if (!(n > 0.0f)) return 0.0f;
  const float c = std::clamp(a.dot(b) / n, -1.0f, 1.0f);
  return std::acos(c) * static_cast<float>(180.0 / std::numbers::pi);
}

// LCCP's convexity criterion with its sanity criterion (Stein et al. 2014; PCL's
// LCCPSegmentation::connIsConvex without the smoothness check) for patches at x_s, x_t with unit
// normals n_s, n_t.
bool IsConvex(const Eigen::Vector3f& x_s, const Eigen::Vector3f& n_s, const Eigen::Vector3f& x_t,
              const Eigen::Vector3f& n_t, float normal_angle, const ConvexityParams& p) {
  const Eigen::Vector3f t_to_s = x_s - x_t;
  if (p.sanity_check) {
    // The angle between the connection and the planes' intersection line, folded into [0, 90],
    // below the threshold: compared as cosines.
    const Eigen::Vector3f line = n_s.cross(n_t);
    const float norms = line.norm() * t_to_s.norm();
    const float threshold = 60.0f / (1.0f + std::exp(-0.25f * (normal_angle - 25.0f)));
    if (!(norms > 0.0f)) return false;  // an angle of 0 (the threshold is always above 0)
    if (std::abs(line.dot(t_to_s)) / norms >
        std::cos(threshold * static_cast<float>(std::numbers::pi / 180.0))) {
      return false;
    }
  }
  // angle(t_to_s, n_s) <= angle(t_to_s, n_t), for unit normals.
  if (t_to_s.dot(n_s) >= t_to_s.dot(n_t)) return true;
  return normal_angle < static_cast<float>(p.concavity_tolerance_deg);
}

// Sliding box sums of radius r along rows [v0, v1), columns [u0, u1): out = sum of in over
// [u - r, u + r] (clipped to the columns).
void BoxRows(const std::vector<Eigen::Vector3f>& in, int w, int u0, int u1, int v0, int v1, int r,
             std::vector<Eigen::Vector3f>& out) {
  for (int v = v0; v < v1; ++v) {
    const Eigen::Vector3f* row = in.data() + static_cast<std::size_t>(v) * w;
    Eigen::Vector3f* o = out.data() + static_cast<std::size_t>(v) * w;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int u = u0; u < std::min(u0 + r, u1); ++u) sum += row[u].cast<double>();
    for (int u = u0; u < u1; ++u) {
      if (u + r < u1) sum += row[u + r].cast<double>();
      if (u - r - 1 >= u0) sum -= row[u - r - 1].cast<double>();
      o[u] = sum.cast<float>();
    }
  }
}

void BoxCols(const std::vector<Eigen::Vector3f>& in, int w, int u0, int u1, int v0, int v1, int r,
             std::vector<Eigen::Vector3f>& out) {
  for (int u = u0; u < u1; ++u) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const auto at = [&](int v) { return in[static_cast<std::size_t>(v) * w + u].cast<double>(); };
    for (int v = v0; v < std::min(v0 + r, v1); ++v) sum += at(v);
    for (int v = v0; v < v1; ++v) {
      if (v + r < v1) sum += at(v + r);
      if (v - r - 1 >= v0) sum -= at(v - r - 1);
      out[static_cast<std::size_t>(v) * w + u] = sum.cast<float>();
    }
  }
}

std::int32_t FindRegion(std::vector<std::int32_t>& parent, std::int32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// LCCP's test on points and normals averaged over a stretch of boundary. Below the concavity
// tolerance the normals are parallel and the test cannot tell a smooth surface from a step
// between two parallel faces (the tops of two boxes of different heights): then the two sides
// are one surface only when the line between them runs within the tolerance of their tangent
// plane.
bool StretchIsConvex(const Eigen::Vector3f& x_a, const Eigen::Vector3f& n_a,
                     const Eigen::Vector3f& x_b, const Eigen::Vector3f& n_b,
                     const ConvexityParams& p) {
  const float angle = AngleDeg(n_a, n_b);
  const auto tolerance = static_cast<float>(p.concavity_tolerance_deg);
  if (angle >= tolerance) return IsConvex(x_a, n_a, x_b, n_b, angle, p);
  const Eigen::Vector3f d = x_a - x_b;
  const float len = d.norm();
  if (!(len > 0.0f)) return true;
  const float off_plane = std::abs((n_a + n_b).normalized().dot(d)) / len;
  return off_plane < std::sin(tolerance * static_cast<float>(std::numbers::pi / 180.0));
}

// The pixel test sees a crease wherever noise tilts two normals apart by more than the tolerance;
// along a real crease between two objects the tilt holds along the boundary. So the boundary of
// two regrown regions is cut into stretches (the image blocks it crosses), each stretch is tested
// on the points and normals pair_offset_px to either side of it, averaged over the stretch, and
// the two regions are joined again when most of the boundary's samples lie on convex stretches.
void MergeConvexBoundaries(const PointCloud& cloud_C, const ConvexityParams& params,
                           const std::vector<Eigen::Vector3f>& normal, int first_label,
                           int last_label, int s, int u0, int u1, int v0, int v1,
                           std::span<std::uint16_t> labels, ConcaveSplitWorkspace* ws) {
  const int w = cloud_C.width;
  const auto& P = cloud_C.points;
  const int num_regions = last_label - first_label;
  const int block = std::max(4, 4 * s);
  const auto blocks_per_row = static_cast<std::uint64_t>(w / block + 1);
  ws->samples.clear();
  const auto region = [&](std::size_t i) { return static_cast<int>(labels[i]) - first_label - 1; };
  constexpr int kDirs[2][2] = {{1, 0}, {0, 1}};
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (labels[i] <= first_label) continue;
      for (const auto& d : kDirs) {
        const int uq = u + d[0], vq = v + d[1];
        if (uq >= u1 || vq >= v1) continue;
        const std::size_t q = static_cast<std::size_t>(vq) * w + uq;
        if (labels[q] <= first_label || labels[q] == labels[i]) continue;
        // Samples s pixels apart across the boundary, perpendicular to it.
        const int ua = u - (s - 1) * d[0], va = v - (s - 1) * d[1];
        const int ub = uq + (s - 1) * d[0], vb = vq + (s - 1) * d[1];
        if (ua < u0 || va < v0 || ub >= u1 || vb >= v1) continue;
        const std::size_t a = static_cast<std::size_t>(va) * w + ua;
        const std::size_t b = static_cast<std::size_t>(vb) * w + ub;
        if (labels[a] != labels[i] || labels[b] != labels[q]) continue;
        if (normal[a].isZero() || normal[b].isZero()) continue;
        std::int32_t ra = region(a), rb = region(b);
        std::size_t sa = a, sb = b;
        if (ra > rb) std::swap(ra, rb), std::swap(sa, sb);
        const std::uint64_t pair = static_cast<std::uint64_t>(ra) * num_regions + rb;
        const std::uint64_t cell =
            static_cast<std::uint64_t>(v / block) * blocks_per_row + u / block;
        ws->samples.push_back(
            {(pair << 24) | cell, static_cast<std::int32_t>(sa), static_cast<std::int32_t>(sb)});
      }
    }
  }
  std::sort(ws->samples.begin(), ws->samples.end(),
            [](const auto& x, const auto& y) { return x.key < y.key; });
  ws->verdicts.clear();
  const std::size_t m = ws->samples.size();
  for (std::size_t k = 0; k < m;) {
    const std::uint64_t pair = ws->samples[k].key >> 24;
    int convex = 0, concave = 0;
    while (k < m && ws->samples[k].key >> 24 == pair) {
      const std::uint64_t key = ws->samples[k].key;
      Eigen::Vector3f x_a = Eigen::Vector3f::Zero(), n_a = x_a, x_b = x_a, n_b = x_a;
      int count = 0;
      for (; k < m && ws->samples[k].key == key; ++k, ++count) {
        const auto a = static_cast<std::size_t>(ws->samples[k].a);
        const auto b = static_cast<std::size_t>(ws->samples[k].b);
        x_a += P[a], n_a += normal[a], x_b += P[b], n_b += normal[b];
      }
      const float inv = 1.0f / static_cast<float>(count);
      const bool ok =
          StretchIsConvex(x_a * inv, n_a.normalized(), x_b * inv, n_b.normalized(), params);
      (ok ? convex : concave) += count;
    }
    if (convex + concave < params.min_boundary_samples) continue;
    ws->verdicts.push_back({static_cast<std::int32_t>(pair / num_regions),
                            static_cast<std::int32_t>(pair % num_regions), convex + concave,
                            convex >= params.merge_min_convex_share * (convex + concave)});
  }
  // Convex boundaries join their regions, the longest first; never two groups that a concave
  // boundary separates (three regions with two convex boundaries and one concave one stay apart
  // across the concave one).
  std::sort(ws->verdicts.begin(), ws->verdicts.end(),
            [](const auto& x, const auto& y) { return x.samples > y.samples; });
  ws->region_parent.resize(static_cast<std::size_t>(num_regions));
  for (int k = 0; k < num_regions; ++k) ws->region_parent[k] = k;
  bool merged = false;
  for (const ConcaveSplitWorkspace::Verdict& e : ws->verdicts) {
    if (!e.convex) continue;
    const std::int32_t ra = FindRegion(ws->region_parent, e.a);
    const std::int32_t rb = FindRegion(ws->region_parent, e.b);
    if (ra == rb) continue;
    bool apart = false;
    for (const ConcaveSplitWorkspace::Verdict& c : ws->verdicts) {
      if (c.convex) continue;
      const std::int32_t ca = FindRegion(ws->region_parent, c.a);
      const std::int32_t cb = FindRegion(ws->region_parent, c.b);
      if ((ca == ra && cb == rb) || (ca == rb && cb == ra)) {
        apart = true;
        break;
      }
    }
    if (apart) continue;
    ws->region_parent[std::max(ra, rb)] = std::min(ra, rb);
    merged = true;
  }
  if (!merged) return;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (labels[i] <= first_label) continue;
      const std::int32_t root = FindRegion(ws->region_parent, region(i));
      labels[i] = static_cast<std::uint16_t>(root + first_label + 1);
    }
  }
}

}  // namespace

float EstimateFocalPx(const PointCloud& cloud_C) {
  const int w = cloud_C.width, h = cloud_C.height;
  float samples[64];
  int n = 0;
  for (int k = 1; k <= 16 && n < 64; ++k) {
    const int v = h * k / 17;
    for (int u = 0; u + 1 < w && n < 64; u += std::max(1, w / 8)) {
      const Eigen::Vector3f& a = cloud_C.points[static_cast<std::size_t>(v) * w + u];
      const Eigen::Vector3f& b = cloud_C.points[static_cast<std::size_t>(v) * w + u + 1];
      if (!(a.z() > 0.0f && b.z() > 0.0f) || !a.allFinite() || !b.allFinite()) continue;
      const float d = b.x() / b.z() - a.x() / a.z();
      if (d > 0.0f) samples[n++] = 1.0f / d;
    }
  }
  if (n == 0) return 0.0f;
  std::nth_element(samples, samples + n / 2, samples + n);
  return samples[n / 2];
}

int SplitConcaveClusters(const PointCloud& cloud_C, const ConvexityParams& params,
                         std::span<std::uint16_t> labels, int num_labels,
                         ConcaveSplitWorkspace* ws) {
  const int w = cloud_C.width, h = cloud_C.height;
  const std::size_t n = labels.size();
  if (num_labels == 0 || w < 3 || h < 3) return num_labels;
  // Window sizes are given for 640-pixel-wide images.
  const float scale = static_cast<float>(w) / 640.0f;
  const int r = std::max(1, static_cast<int>(std::lround(params.normal_radius_px * scale)));
  const int s = std::max(1, static_cast<int>(std::lround(params.pair_offset_px * scale)));

  // Bounding box of the labelled pixels.
  int u0 = w, u1 = 0, v0 = h, v1 = 0;
  for (int v = 0; v < h; ++v) {
    const std::uint16_t* row = labels.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      if (!row[u]) continue;
      u0 = std::min(u0, u), u1 = std::max(u1, u + 1);
      v0 = std::min(v0, v), v1 = std::max(v1, v + 1);
    }
  }
  const auto& P = cloud_C.points;
  const auto L = [&](int u, int v) { return labels[static_cast<std::size_t>(v) * w + u]; };

  // 3D gradients between same-cluster neighbours, box-summed: their cross product is the normal
  // (PCL's average-3D-gradient estimate, restricted to the cluster).
  // Buffers keep the frame's size; only the rows of the bounding box are cleared and used.
  ws->gh.resize(n);
  ws->gv.resize(n);
  ws->tmp.resize(n);
  ws->crease.resize(n);
  ws->piece.resize(n);
  ws->queue.resize(n);
  const std::size_t row0 = static_cast<std::size_t>(v0) * w,
                    row1 = static_cast<std::size_t>(v1) * w;
  std::fill(ws->gh.begin() + row0, ws->gh.begin() + row1, Eigen::Vector3f::Zero());
  std::fill(ws->gv.begin() + row0, ws->gv.begin() + row1, Eigen::Vector3f::Zero());
  std::fill(ws->crease.begin() + row0, ws->crease.begin() + row1, 0);
  std::fill(ws->piece.begin() + row0, ws->piece.begin() + row1, -1);
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::uint16_t l = L(u, v);
      if (!l) continue;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (u > 0 && u + 1 < w && L(u - 1, v) == l && L(u + 1, v) == l)
        ws->gh[i] = P[i + 1] - P[i - 1];
      if (v > 0 && v + 1 < h && L(u, v - 1) == l && L(u, v + 1) == l)
        ws->gv[i] = P[i + w] - P[i - w];
    }
  }
  BoxRows(ws->gh, w, u0, u1, v0, v1, r, ws->tmp);
  BoxCols(ws->tmp, w, u0, u1, v0, v1, r, ws->gh);
  BoxRows(ws->gv, w, u0, u1, v0, v1, r, ws->tmp);
  BoxCols(ws->tmp, w, u0, u1, v0, v1, r, ws->gv);
  // ws->gh now holds the unit normals (zero where undefined), facing the camera.
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      Eigen::Vector3f nrm = Eigen::Vector3f::Zero();
      if (labels[i]) {
        nrm = ws->gh[i].cross(ws->gv[i]);
        const float len = nrm.norm();
        nrm = len > 0.0f ? Eigen::Vector3f(nrm / len) : Eigen::Vector3f::Zero();
        if (nrm.dot(P[i]) > 0.0f) nrm = -nrm;
      }
      ws->gh[i] = nrm;
    }
  }
  const std::vector<Eigen::Vector3f>& normal = ws->gh;

  // Crease pixels: of the pixel pairs straddling a pixel at +-s along 4 directions, those whose
  // normals differ by more than the tolerance cross an edge; the one whose connection runs most
  // nearly across the edge (perpendicular to the tangent planes' intersection line) is tested, a
  // crease when LCCP calls it concave. A pair crossing the edge obliquely runs partly along that
  // line and fails LCCP's sanity criterion at a convex edge too (at 90 degrees between the faces
  // the criterion rejects connections within 60 degrees of the line); of the 4 directions one
  // is within 22.5 degrees of perpendicular.
  const float cos_tolerance =
      std::cos(static_cast<float>(params.concavity_tolerance_deg * std::numbers::pi / 180.0));
  constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const std::uint16_t l = labels[i];
      if (!l) continue;
      float best = 2.0f;  // |cos| of the angle between connection and intersection line
      std::size_t best_a = 0, best_b = 0;
      for (const auto& d : kDirs) {
        const int ua = u - s * d[0], va = v - s * d[1], ub = u + s * d[0], vb = v + s * d[1];
        if (ua < 0 || ub < 0 || ua >= w || ub >= w || va < 0 || vb < 0 || va >= h || vb >= h) {
          continue;
        }
        const std::size_t a = static_cast<std::size_t>(va) * w + ua;
        const std::size_t b = static_cast<std::size_t>(vb) * w + ub;
        if (labels[a] != l || labels[b] != l || normal[a].isZero() || normal[b].isZero()) continue;
        // Normals within the tolerance are convex whatever the geometry.
        if (normal[a].dot(normal[b]) >= cos_tolerance) continue;
        const Eigen::Vector3f line = normal[a].cross(normal[b]);
        const Eigen::Vector3f t = P[a] - P[b];
        const float norms = line.norm() * t.norm();
        const float along = norms > 0.0f ? std::abs(line.dot(t)) / norms : 1.0f;
        if (along < best) best = along, best_a = a, best_b = b;
      }
      if (best > 1.5f) continue;
      const float normal_angle = AngleDeg(normal[best_a], normal[best_b]);
      if (!IsConvex(P[best_a], normal[best_a], P[best_b], normal[best_b], normal_angle, params)) {
        ws->crease[i] = 1;
      }
    }
  }

  // Pieces: 4-connected non-crease pixels of one cluster.
  ws->piece_size.clear();
  ws->piece_cluster.clear();
  const float f = EstimateFocalPx(cloud_C);
  const double area = params.min_piece_area_m2;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!labels[i] || ws->crease[i] || ws->piece[i] >= 0) continue;
      const auto id = static_cast<std::int32_t>(ws->piece_size.size());
      const std::uint16_t l = labels[i];
      std::size_t head = 0, tail = 0;
      ws->queue[tail++] = static_cast<std::int32_t>(i);
      ws->piece[i] = id;
      double piece_area = 0.0;
      while (head < tail) {
        const auto q = static_cast<std::size_t>(ws->queue[head++]);
        // Area of the pixel's footprint on a plane facing the camera at its depth.
        const double z = P[q].z();
        piece_area += f > 0.0f ? (z / f) * (z / f) : 0.0;
        const int qu = static_cast<int>(q % w), qv = static_cast<int>(q / w);
        const int nb[4][2] = {{qu - 1, qv}, {qu + 1, qv}, {qu, qv - 1}, {qu, qv + 1}};
        for (const auto& c : nb) {
          if (c[0] < u0 || c[0] >= u1 || c[1] < v0 || c[1] >= v1) continue;
          const std::size_t k = static_cast<std::size_t>(c[1]) * w + c[0];
          if (labels[k] != l || ws->crease[k] || ws->piece[k] >= 0) continue;
          ws->piece[k] = id;
          ws->queue[tail++] = static_cast<std::int32_t>(k);
        }
      }
      ws->piece_size.push_back(piece_area >= area ? 1 : 0);  // 1 = big enough to be a seed
      ws->piece_cluster.push_back(l);
    }
  }
  const auto num_pieces = static_cast<std::int32_t>(ws->piece_size.size());
  ws->seeds.assign(static_cast<std::size_t>(num_labels) + 1, 0);
  for (std::int32_t k = 0; k < num_pieces; ++k)
    ws->seeds[ws->piece_cluster[k]] += ws->piece_size[k];

  // New labels: clusters with fewer than two seeds keep theirs; each seed of the others gets one.
  int next = num_labels;
  ws->new_label.assign(static_cast<std::size_t>(num_pieces), 0);
  ws->cluster_of.assign(static_cast<std::size_t>(num_labels) + 1, 0);
  for (std::int32_t k = 0; k < num_pieces; ++k) {
    if (ws->seeds[ws->piece_cluster[k]] >= 2 && ws->piece_size[k] && next < 65535) {
      ws->new_label[k] = ++next;
      ws->cluster_of.push_back(ws->piece_cluster[k]);
    }
  }
  if (next == num_labels) return num_labels;

  // Regrow: breadth-first from every seed pixel of a split cluster over the rest of that cluster
  // (creases and small pieces), 8-connected, each pixel taking the first seed that reaches it.
  std::size_t head = 0, tail = 0;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!labels[i] || ws->seeds[labels[i]] < 2) continue;
      const std::int32_t p = ws->piece[i];
      if (p >= 0 && ws->new_label[p]) {
        ws->queue[tail++] = static_cast<std::int32_t>(i);
      } else {
        ws->crease[i] = 2;  // to be regrown
      }
    }
  }
  for (std::size_t k = 0; k < tail; ++k) {
    const auto i = static_cast<std::size_t>(ws->queue[k]);
    labels[i] = static_cast<std::uint16_t>(ws->new_label[ws->piece[i]]);
  }
  while (head < tail) {
    const auto q = static_cast<std::size_t>(ws->queue[head++]);
    const int qu = static_cast<int>(q % w), qv = static_cast<int>(q / w);
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        const int cu = qu + du, cv = qv + dv;
        if (cu < u0 || cu >= u1 || cv < v0 || cv >= v1) continue;
        const std::size_t k = static_cast<std::size_t>(cv) * w + cu;
        if (ws->crease[k] != 2 || labels[k] != ws->cluster_of[labels[q]]) continue;
        ws->crease[k] = 0;
        labels[k] = labels[q];
        ws->queue[tail++] = static_cast<std::int32_t>(k);
      }
    }
  }
  // Pixels no seed reached.
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (ws->crease[i] == 2) labels[i] = 0;
    }
  }
  if (params.merge_convex_boundaries) {
    MergeConvexBoundaries(cloud_C, params, normal, num_labels, next, s, u0, u1, v0, v1, labels, ws);
  }
  return next;
}

}  // namespace pushgrasp::detail
