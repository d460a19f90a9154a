#include "pushgrasp/core/filter/temporal_filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "../check.h"

namespace pushgrasp {

using detail::Check;
using detail::Finite;

void TemporalFilterParams::Validate() const {
  Check(kappa >= 1, "kappa", "must be >= 1", kappa);
  Check(Finite(eps_T_m) && eps_T_m > 0, "eps_T_m", "must be finite and > 0", eps_T_m);
  Check(Finite(eps_A_rad) && eps_A_rad > 0 && eps_A_rad <= std::numbers::pi, "eps_A_rad",
        "must be in (0, pi]", eps_A_rad);
  Check(l_min >= 1, "l_min", "must be >= 1", l_min);
}

float AngularDistance(const Eigen::Matrix3f& R_a, const Eigen::Matrix3f& R_b,
                      bool half_turn_symmetric) {
  const Eigen::Matrix3f M = R_a.transpose() * R_b;
  float trace = M.trace();
  if (half_turn_symmetric) trace = std::max(trace, -M(0, 0) - M(1, 1) + M(2, 2));
  return std::acos(std::clamp(0.5f * (trace - 1.0f), -1.0f, 1.0f));
}

void PushFrame(std::span<const GraspHypothesis> hypotheses, const TemporalFilterParams& params,
               TemporalFilterState* state) {
  params.Validate();
  if (state->frames.size() != static_cast<std::size_t>(params.kappa)) {
    state->frames.resize(static_cast<std::size_t>(params.kappa));
    ClearFrames(state);
  }
  state->newest = (state->newest + 1) % params.kappa;
  state->frames[static_cast<std::size_t>(state->newest)].assign(hypotheses.begin(),
                                                                hypotheses.end());
  state->num_frames = std::min(state->num_frames + 1, params.kappa);
}

void ClearFrames(TemporalFilterState* state) {
  for (auto& f : state->frames) f.clear();
  state->newest = -1;
  state->num_frames = 0;
}

namespace {

constexpr long long kCellMask = (1LL << 21) - 1;

long long CellKey(int ix, int iy, int iz) {
  return ((static_cast<long long>(ix) & kCellMask) << 42) |
         ((static_cast<long long>(iy) & kCellMask) << 21) |
         (static_cast<long long>(iz) & kCellMask);
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

void FilterHypotheses(const TemporalFilterParams& params, TemporalFilterState* state,
                      std::vector<FilteredHypothesis>* out) {
  params.Validate();
  out->clear();
  auto& s = state->scratch;
  s.all.clear();
  s.age.clear();
  const int kappa = static_cast<int>(state->frames.size());
  for (int a = 0; a < state->num_frames; ++a) {
    const int f = (state->newest - a + kappa) % kappa;
    for (const GraspHypothesis& g : state->frames[static_cast<std::size_t>(f)]) {
      if (!g.X_FG.translation().allFinite()) continue;
      s.all.push_back(&g);
      s.age.push_back(a);
    }
  }
  const int n = static_cast<int>(s.all.size());
  if (n == 0) return;

  const float inv_cell = static_cast<float>(1.0 / params.eps_T_m);
  auto cell_of = [&](int i) -> Eigen::Vector3i {
    return (s.all[i]->X_FG.translation() * inv_cell).array().floor().cast<int>();
  };
  s.cell_keys.resize(n);
  s.cell_keys_order.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3i c = cell_of(i);
    s.cell_keys[i] = CellKey(c.x(), c.y(), c.z());
  }
  std::iota(s.cell_keys_order.begin(), s.cell_keys_order.end(), 0);
  std::sort(s.cell_keys_order.begin(), s.cell_keys_order.end(), [&](int a, int b) {
    return s.cell_keys[a] < s.cell_keys[b] || (s.cell_keys[a] == s.cell_keys[b] && a < b);
  });
  auto key_at = [&](int k) { return s.cell_keys[s.cell_keys_order[k]]; };

  s.support.assign(n, 1);  // theta_g holds g itself
  s.spread.assign(n, 0.0f);
  s.parent.resize(n);
  std::iota(s.parent.begin(), s.parent.end(), 0);
  const float eps_t2 = static_cast<float>(params.eps_T_m * params.eps_T_m);
  const float eps_a = static_cast<float>(params.eps_A_rad);
  const float inv_eps_t = static_cast<float>(1.0 / params.eps_T_m);
  // Walk the occupied cells in key order; each looks up its 27 neighbour cells once, and each
  // pair of hypotheses is compared once (from the one earlier in key order).
  std::array<std::pair<int, int>, 27> ranges;
  for (int run = 0; run < n;) {
    int run_end = run + 1;
    while (run_end < n && key_at(run_end) == key_at(run)) ++run_end;
    const Eigen::Vector3i c = cell_of(s.cell_keys_order[run]);
    int num_ranges = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const long long key = CellKey(c.x() + dx, c.y() + dy, c.z() + dz);
          if (key < key_at(run)) continue;  // that cell compares with this one itself
          int lo = run, hi = n;
          while (lo < hi) {
            const int mid = (lo + hi) / 2;
            if (key_at(mid) < key) {
              lo = mid + 1;
            } else {
              hi = mid;
            }
          }
          int end = lo;
          while (end < n && key_at(end) == key) ++end;
          if (end > lo) ranges[num_ranges++] = {lo, end};
        }
      }
    }
    for (int ki = run; ki < run_end; ++ki) {
      const int i = s.cell_keys_order[ki];
      const Eigen::Vector3f p = s.all[i]->X_FG.translation();
      const Eigen::Matrix3f R = s.all[i]->X_FG.linear();
      for (int r = 0; r < num_ranges; ++r) {
        for (int kj = std::max(ranges[r].first, ki + 1); kj < ranges[r].second; ++kj) {
          const int j = s.cell_keys_order[kj];
          const float dt2 = (s.all[j]->X_FG.translation() - p).squaredNorm();
          if (dt2 >= eps_t2) continue;
          const float da = AngularDistance(R, s.all[j]->X_FG.linear(), params.half_turn_symmetric);
          if (da >= eps_a) continue;
          const float w = std::sqrt(dt2) * inv_eps_t + da / eps_a;
          ++s.support[i];
          ++s.support[j];
          s.spread[i] += w;
          s.spread[j] += w;
          const int ri = Find(s.parent, i);
          const int rj = Find(s.parent, j);
          if (ri != rj) s.parent[std::max(ri, rj)] = std::min(ri, rj);
        }
      }
    }
    run = run_end;
  }

  s.best.assign(n, -1);
  auto better = [&](int a, int b) {
    if (s.support[a] != s.support[b]) return s.support[a] > s.support[b];
    if (s.spread[a] != s.spread[b]) return s.spread[a] < s.spread[b];
    if (s.age[a] != s.age[b]) return s.age[a] < s.age[b];
    return a < b;
  };
  std::vector<int>& cluster_size = s.cell_keys_order;
  std::fill(cluster_size.begin(), cluster_size.end(), 0);
  for (int i = 0; i < n; ++i) {
    const int r = Find(s.parent, i);
    ++cluster_size[r];
    if (s.best[r] < 0 || better(i, s.best[r])) s.best[r] = i;
  }
  for (int r = 0; r < n; ++r) {
    const int b = s.best[r];
    if (b < 0 || s.support[b] < params.l_min) continue;
    out->push_back({*s.all[b], s.support[b], cluster_size[r], s.age[b]});
  }
  std::stable_sort(out->begin(), out->end(),
                   [](const FilteredHypothesis& a, const FilteredHypothesis& b) {
                     if (a.support != b.support) return a.support > b.support;
                     return a.frame_age < b.frame_age;
                   });
}

}  // namespace pushgrasp
