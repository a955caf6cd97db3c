#include "uavsim/engine/separation.h"

#include <algorithm>
#include <cmath>

namespace uavsim::engine {
namespace {

// The steering speed asked of a pair: the gap still missing, closed in the time left before the
// closest approach (at least this long, so a conflict already at hand is not answered with an
// unbounded speed), with a margin for the velocity loop's lag (it settles in about 0.5 s).
constexpr double kSteerGain = 1.5;
constexpr double kMinTimeToCloseS = 1.0;
// Below this the miss or relative vector has no direction worth trusting [m, m/s].
constexpr double kTiny = 1e-6;

std::int64_t CellKey(std::int64_t ix, std::int64_t iy) {
  return (ix << 32) | static_cast<std::uint32_t>(static_cast<std::int32_t>(iy));
}

}  // namespace

Separation::Separation(const SeparationSpec& spec)
    : spec_(spec),
      cell_m_(spec.max_closing_mps * spec.horizon_s + spec.horizontal_m),
      conflict_{spec.horizontal_m, spec.vertical_m, spec.horizon_s} {
  // Between two searches the pairs move apart or together by at most the closing speed times the
  // time since the search, and their look-ahead ends that much later.
  const double window_s = (spec.search_every - 1) * spec.call_dt_s;
  const double margin_m = spec.max_closing_mps * window_s;
  watch_ = {spec.horizontal_m + margin_m, spec.vertical_m + margin_m, spec.horizon_s + window_s};
}

const std::vector<Eigen::Vector2d>& Separation::Steer(const std::vector<SeparationInput>& uavs) {
  if (calls_++ % spec_.search_every == 0 || steer_.size() != uavs.size()) Search(uavs);
  steer_.assign(uavs.size(), Eigen::Vector2d::Zero());
  conflicts_ = 0;
  for (const auto& [a, b] : watched_) Resolve(a, b, uavs);
  for (Eigen::Vector2d& s : steer_) {
    const double speed = s.norm();
    if (speed > spec_.max_avoid_mps) s *= spec_.max_avoid_mps / speed;
  }
  return steer_;
}

void Separation::Search(const std::vector<SeparationInput>& uavs) {
  const int n = static_cast<int>(uavs.size());
  watched_.clear();
  cells_.clear();
  const auto cell_of = [this](const Eigen::Vector3d& p) {
    return std::make_pair(static_cast<std::int64_t>(std::floor(p.x() / cell_m_)),
                          static_cast<std::int64_t>(std::floor(p.y() / cell_m_)));
  };
  for (int i = 0; i < n; ++i) {
    if (!uavs[i].flying) continue;
    const auto [ix, iy] = cell_of(uavs[i].p_W);
    cells_.emplace_back(CellKey(ix, iy), i);
  }
  std::sort(cells_.begin(), cells_.end());
  // A pair is looked at once, from its lower id; the UAVs in id order and each cell's UAVs in id
  // order fix the order in which steering adds up.
  for (int a = 0; a < n; ++a) {
    if (!uavs[a].flying) continue;
    const auto [ix, iy] = cell_of(uavs[a].p_W);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t key = CellKey(ix + dx, iy + dy);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(key, a + 1));
        for (; it != cells_.end() && it->first == key; ++it) {
          const int b = it->second;
          if ((uavs[a].yields || uavs[b].yields) && Closest(uavs[a], uavs[b], watch_)) watched_.emplace_back(a, b);
        }
      }
    }
  }
}

std::optional<Separation::Approach> Separation::Closest(const SeparationInput& a, const SeparationInput& b,
                                                         const Zone& zone) const {
  const Eigen::Vector3d d = a.p_W - b.p_W;
  const Eigen::Vector3d w = a.v_W - b.v_W;
  // The straight-line motions are within the zone's height of each other during [t0, t1] of
  // the horizon (all of it for two UAVs at one height, none for two far apart in height) ...
  double t0 = 0.0;
  double t1 = zone.horizon_s;
  if (std::abs(w.z()) > kTiny) {
    const double ta = (-zone.vertical_m - d.z()) / w.z();
    const double tb = (zone.vertical_m - d.z()) / w.z();
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  } else if (std::abs(d.z()) >= zone.vertical_m) {
    return std::nullopt;
  }
  if (t0 > t1) return std::nullopt;
  // ... and inside the zone when, during that window, they come within its radius.
  const Eigen::Vector2d dh = d.head<2>();
  const Eigen::Vector2d wh = w.head<2>();
  const double w2 = wh.squaredNorm();
  const double t = w2 > kTiny * kTiny ? std::clamp(-dh.dot(wh) / w2, t0, t1) : t0;
  const Eigen::Vector2d miss = dh + wh * t;
  if (miss.norm() >= zone.horizontal_m) return std::nullopt;
  return Approach{miss, wh, t};
}

void Separation::Resolve(int a, int b, const std::vector<SeparationInput>& uavs) {
  const SeparationInput& ua = uavs[a];
  const SeparationInput& ub = uavs[b];
  if (!ua.flying || !ub.flying || (!ua.yields && !ub.yields)) return;
  const std::optional<Approach> approach = Closest(ua, ub, conflict_);
  if (!approach) return;
  ++conflicts_;
  const Eigen::Vector2d& miss = approach->miss;
  const Eigen::Vector2d& wh = approach->relative_velocity;
  const double miss_m = miss.norm();
  const Eigen::Vector2d dh = (ua.p_W - ub.p_W).head<2>();
  Eigen::Vector2d away;
  if (miss_m > kTiny) {
    away = miss / miss_m;
  } else if (wh.norm() > kTiny) {
    away = Eigen::Vector2d(-wh.y(), wh.x()) / wh.norm();  // head on: a keeps left, b right
  } else if (dh.norm() > kTiny) {
    away = dh / dh.norm();
  } else {
    away = Eigen::Vector2d::UnitX();
  }
  const double speed = kSteerGain * (spec_.horizontal_m - miss_m) / std::max(approach->t_s, kMinTimeToCloseS);
  const double share_a = ua.yields ? (ub.yields ? 0.5 : 1.0) : 0.0;
  steer_[a] += share_a * speed * away;
  steer_[b] -= (1.0 - share_a) * speed * away;
}

}  // namespace uavsim::engine
