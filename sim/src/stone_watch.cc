#include "pushgrasp/sim/stone_watch.h"

#include <algorithm>
#include <stdexcept>

namespace pushgrasp::sim {

std::string_view ToString(StonePlace place) {
  switch (place) {
    case StonePlace::kBed:
      return "bed";
    case StonePlace::kContainer:
      return "container";
    case StonePlace::kElsewhere:
      return "elsewhere";
    case StonePlace::kLost:
      return "lost";
  }
  return "?";
}

void StoneWatchParams::Validate() const {
  if (!(lost_below_bed_m > 0))
    throw std::invalid_argument("StoneWatchParams.lost_below_bed_m: must be > 0");
}

StoneWatch::StoneWatch(double bed_surface_z_m, const StoneWatchParams& params)
    : lost_below_z_m_((params.Validate(), bed_surface_z_m - params.lost_below_bed_m)) {}

StonePlace StoneWatch::Classify(const StoneTruth& s, bool in_robot_container) const {
  if (in_robot_container || s.in_container) return StonePlace::kContainer;
  if (s.in_workspace) return StonePlace::kBed;
  if (s.X_WS.translation().z() < lost_below_z_m_) return StonePlace::kLost;
  return StonePlace::kElsewhere;
}

std::vector<StoneLoss> StoneWatch::Update(const GroundTruth& truth,
                                          const std::vector<int>& in_robot_container) {
  std::vector<StoneLoss> lost;
  for (const StoneTruth& s : truth.stones) {
    if (s.index < 0) throw std::invalid_argument("StoneWatch::Update: negative stone index");
    if (static_cast<std::size_t>(s.index) >= tracks_.size())
      tracks_.resize(s.index + 1, Track{StonePlace::kBed, truth.time_s, false});
    Track& t = tracks_[s.index];
    const bool robot = std::find(in_robot_container.begin(), in_robot_container.end(), s.index) !=
                       in_robot_container.end();
    const StonePlace place = Classify(s, robot);
    if (place == StonePlace::kBed || place == StonePlace::kContainer) {
      t.settled = place;
      t.left_s = truth.time_s;
      t.lost = false;
    } else if (place == StonePlace::kLost && !t.lost) {
      t.lost = true;
      lost.push_back({s.index, t.settled, t.left_s, truth.time_s, s.X_WS.translation()});
    }
  }
  return lost;
}

}  // namespace pushgrasp::sim
