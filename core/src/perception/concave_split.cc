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

// LCCP's sanity criterion: the cosine of the largest angle between the connection of two patches
// and their tangent planes' intersection line (folded into [0, 90] degrees) at which the pair is
// not convex, for normals normal_angle degrees apart.
float SanityCos(float normal_angle) {
  const float threshold = 60.0f / (1.0f + std::exp(-0.25f * (normal_angle - 25.0f)));
  return std::cos(threshold * static_cast<float>(std::numbers::pi / 180.0));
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
    if (!(norms > 0.0f)) return false;  // an angle of 0 (the threshold is always above 0)
    if (std::abs(line.dot(t_to_s)) / norms > SanityCos(normal_angle)) return false;
  }
  // angle(t_to_s, n_s) <= angle(t_to_s, n_t), for unit normals.
  if (t_to_s.dot(n_s) >= t_to_s.dot(n_t)) return true;
  return normal_angle < static_cast<float>(p.concavity_tolerance_deg);
}

// Sliding box sums of radius r along rows [v0, v1), columns [u0, u1): out = sum of in over
// [u - r, u + r] (clipped to the columns). Float running sums: over a row the rounding error
// stays below 1e-5 of the gradients' size, far below the noise.
void BoxRows(const std::vector<Eigen::Vector3f>& in, int w, int u0, int u1, int v0, int v1, int r,
             std::vector<Eigen::Vector3f>& out) {
  for (int v = v0; v < v1; ++v) {
    const Eigen::Vector3f* row = in.data() + static_cast<std::size_t>(v) * w;
    Eigen::Vector3f* o = out.data() + static_cast<std::size_t>(v) * w;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int u = u0; u < std::min(u0 + r, u1); ++u) sum += row[u];
    for (int u = u0; u < u1; ++u) {
      if (u + r < u1) sum += row[u + r];
      if (u - r - 1 >= u0) sum -= row[u - r - 1];
      o[u] = sum;
    }
  }
}

// The same along columns, row by row (sequential memory), with one running sum per column in
// `acc`.
void BoxCols(const std::vector<Eigen::Vector3f>& in, int w, int u0, int u1, int v0, int v1, int r,
             std::vector<Eigen::Vector3f>& acc, std::vector<Eigen::Vector3f>& out) {
  acc.resize(static_cast<std::size_t>(w));
  std::fill(acc.begin() + u0, acc.begin() + u1, Eigen::Vector3f::Zero());
  const auto row = [&](int v) { return in.data() + static_cast<std::size_t>(v) * w; };
  for (int v = v0; v < std::min(v0 + r, v1); ++v) {
    const Eigen::Vector3f* x = row(v);
    for (int u = u0; u < u1; ++u) acc[u] += x[u];
  }
  for (int v = v0; v < v1; ++v) {
    if (v + r < v1) {
      const Eigen::Vector3f* x = row(v + r);
      for (int u = u0; u < u1; ++u) acc[u] += x[u];
    }
    if (v - r - 1 >= v0) {
      const Eigen::Vector3f* x = row(v - r - 1);
      for (int u = u0; u < u1; ++u) acc[u] -= x[u];
    }
    Eigen::Vector3f* o = out.data() + static_cast<std::size_t>(v) * w;
    std::copy(acc.begin() + u0, acc.begin() + u1, o + u0);
  }
}

// The unit normal at pixel i from the box-summed gradients (zero where undefined), facing the
// camera.
Eigen::Vector3f NormalAt(const ConcaveSplitWorkspace& ws, const Eigen::Vector3f& p, std::size_t i) {
  const Eigen::Vector3f nrm = ws.gh[i].cross(ws.gv[i]);
  const float len = nrm.norm();
  if (!(len > 0.0f)) return Eigen::Vector3f::Zero();
  return nrm.dot(p) > 0.0f ? Eigen::Vector3f(-nrm / len) : Eigen::Vector3f(nrm / len);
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
// on the points and normals 3 * pair_offset_px to either side of it, averaged over the stretch,
// and the two regions are joined again when most of the boundary's samples lie on convex
// stretches.
void MergeConvexBoundaries(const PointCloud& cloud_C, const ConvexityParams& params,
                           int first_label, int last_label, int s, int u0, int u1, int v0, int v1,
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
        // Samples 3 * s pixels from the boundary on either side, perpendicular to it.
        const int ua = u - (3 * s - 1) * d[0], va = v - (3 * s - 1) * d[1];
        const int ub = uq + (3 * s - 1) * d[0], vb = vq + (3 * s - 1) * d[1];
        if (ua < u0 || va < v0 || ub >= u1 || vb >= v1) continue;
        const std::size_t a = static_cast<std::size_t>(va) * w + ua;
        const std::size_t b = static_cast<std::size_t>(vb) * w + ub;
        if (labels[a] != labels[i] || labels[b] != labels[q]) continue;
        if (NormalAt(*ws, P[a], a).isZero() || NormalAt(*ws, P[b], b).isZero()) continue;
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
        x_a += P[a], n_a += NormalAt(*ws, P[a], a), x_b += P[b], n_b += NormalAt(*ws, P[b], b);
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
  ws->normal_label.resize(n);
  ws->piece.resize(n);
  ws->queue.resize(n);
  const std::size_t row0 = static_cast<std::size_t>(v0) * w,
                    row1 = static_cast<std::size_t>(v1) * w;
  std::fill(ws->crease.begin() + row0, ws->crease.begin() + row1, 0);
  std::fill(ws->piece.begin() + row0, ws->piece.begin() + row1, -1);
  // Every pixel of the box is written (zero off the cluster), so gh and gv need no clearing.
  for (int v = v0; v < v1; ++v) {
    Eigen::Vector3f* gh = ws->gh.data() + static_cast<std::size_t>(v) * w;
    Eigen::Vector3f* gv = ws->gv.data() + static_cast<std::size_t>(v) * w;
    for (int u = u0; u < u1; ++u) {
      const std::uint16_t l = L(u, v);
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      gh[u] = l && u > 0 && u + 1 < w && L(u - 1, v) == l && L(u + 1, v) == l
                  ? Eigen::Vector3f(P[i + 1] - P[i - 1])
                  : Eigen::Vector3f::Zero();
      gv[u] = l && v > 0 && v + 1 < h && L(u, v - 1) == l && L(u, v + 1) == l
                  ? Eigen::Vector3f(P[i + w] - P[i - w])
                  : Eigen::Vector3f::Zero();
    }
  }
  BoxRows(ws->gh, w, u0, u1, v0, v1, r, ws->tmp);
  BoxCols(ws->tmp, w, u0, u1, v0, v1, r, ws->acc, ws->gh);
  BoxRows(ws->gv, w, u0, u1, v0, v1, r, ws->tmp);
  BoxCols(ws->tmp, w, u0, u1, v0, v1, r, ws->acc, ws->gv);
  // Unit normals into ws->tmp (the box sums stay in gh, gv for the joins below). When the pair
  // offset is even, the crease test runs on every second pixel of every second row (a crease
  // marks the 2x2 block; the pairs it tests lie on that grid too), a quarter of the work.
  const int g = s % 2 == 0 ? 2 : 1;
  const int gu0 = (u0 + g - 1) / g * g, gv0 = (v0 + g - 1) / g * g;
  for (int v = gv0; v < v1; v += g) {
    for (int u = gu0; u < u1; u += g) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3f nrm =
          labels[i] ? NormalAt(*ws, P[i], i) : Eigen::Vector3f(Eigen::Vector3f::Zero());
      ws->tmp[i] = nrm;
      ws->normal_label[i] = nrm.isZero() ? 0 : labels[i];
    }
  }
  const std::vector<Eigen::Vector3f>& normal = ws->tmp;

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
  std::ptrdiff_t step[4];
  for (int k = 0; k < 4; ++k)
    step[k] = static_cast<std::ptrdiff_t>(s) * (kDirs[k][0] + kDirs[k][1] * w);
  const std::uint16_t* nl = ws->normal_label.data();
  for (int v = gv0; v < v1; v += g) {
    for (int u = gu0; u < u1; u += g) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const std::uint16_t l = labels[i];
      if (!l) continue;
      const bool inside = u >= s && u + s < w && v >= s && v + s < h;
      float best = 2.0f;  // squared cosine of the angle between connection and intersection line
      std::size_t best_a = 0, best_b = 0;
      for (int k = 0; k < 4; ++k) {
        if (!inside) {
          const int ua = u - s * kDirs[k][0], va = v - s * kDirs[k][1];
          const int ub = u + s * kDirs[k][0], vb = v + s * kDirs[k][1];
          if (ua < 0 || ub < 0 || ua >= w || ub >= w || va < 0 || vb < 0 || va >= h || vb >= h) {
            continue;
          }
        }
        const std::size_t a = i - step[k], b = i + step[k];
        // labels first: a pixel outside the bounding box has no current normal label.
        if (labels[a] != l || labels[b] != l || nl[a] != l || nl[b] != l) continue;
        // Normals within the tolerance are convex whatever the geometry.
        if (normal[a].dot(normal[b]) >= cos_tolerance) continue;
        const Eigen::Vector3f line = normal[a].cross(normal[b]);
        const Eigen::Vector3f t = P[a] - P[b];
        const float norms2 = line.squaredNorm() * t.squaredNorm();
        const float dot = line.dot(t);
        const float along2 = norms2 > 0.0f ? dot * dot / norms2 : 1.0f;
        if (along2 < best) best = along2, best_a = a, best_b = b;
      }
      if (best > 1.5f) continue;
      // IsConvex for a pair beyond the tolerance, cheapest test first: concave by the main
      // criterion, or convex but failing the sanity criterion (best is the squared cosine it
      // compares).
      const Eigen::Vector3f t = P[best_a] - P[best_b];
      bool crease = t.dot(normal[best_a]) < t.dot(normal[best_b]);
      if (!crease && params.sanity_check) {
        const float c = SanityCos(AngleDeg(normal[best_a], normal[best_b]));
        crease = best > c * c;
      }
      if (!crease) continue;
      for (int dv = 0; dv < g && v + dv < v1; ++dv) {
        for (int du = 0; du < g && u + du < u1; ++du) {
          const std::size_t k = i + static_cast<std::size_t>(dv) * w + du;
          if (labels[k] == l) ws->crease[k] = 1;
        }
      }
    }
  }

  // Pieces: 4-connected non-crease pixels of one cluster, by union-find over the pixels in one
  // raster pass (each set under its first pixel, ws->queue holding the parents), then one pass
  // numbering the sets and adding up their areas.
  ws->piece_size.clear();
  ws->piece_cluster.clear();
  ws->piece_area.clear();
  const float f = EstimateFocalPx(cloud_C);
  std::vector<std::int32_t>& parent = ws->queue;
  const auto open = [&](std::size_t k) { return labels[k] && !ws->crease[k]; };
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!open(i)) continue;
      std::int32_t root = static_cast<std::int32_t>(i);
      if (u > u0 && labels[i - 1] == labels[i] && open(i - 1)) {
        root = FindRegion(parent, static_cast<std::int32_t>(i - 1));
      }
      if (v > v0 && labels[i - w] == labels[i] && open(i - w)) {
        const std::int32_t up = FindRegion(parent, static_cast<std::int32_t>(i - w));
        if (root == static_cast<std::int32_t>(i)) {
          root = up;
        } else if (up != root) {
          parent[std::max(up, root)] = std::min(up, root);
          root = std::min(up, root);
        }
      }
      parent[i] = root;
    }
  }
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!open(i)) continue;
      const std::int32_t root = FindRegion(parent, static_cast<std::int32_t>(i));
      std::int32_t id;
      if (root == static_cast<std::int32_t>(i)) {
        id = static_cast<std::int32_t>(ws->piece_area.size());
        ws->piece_area.push_back(0.0);
        ws->piece_cluster.push_back(labels[i]);
      } else {
        id = ws->piece[static_cast<std::size_t>(root)];
      }
      ws->piece[i] = id;
      const double z = P[i].z();
      ws->piece_area[id] += z * z;  // the pixel's footprint facing the camera, times f^2
    }
  }
  const double area_f2 = params.min_piece_area_m2 * static_cast<double>(f) * f;
  for (const double a : ws->piece_area) {
    ws->piece_size.push_back(f > 0.0f && a >= area_f2 ? 1 : 0);  // 1 = big enough to be a seed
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
    MergeConvexBoundaries(cloud_C, params, num_labels, next, s, u0, u1, v0, v1, labels, ws);
  }
  return next;
}

}  // namespace pushgrasp::detail
