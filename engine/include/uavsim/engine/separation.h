// Separation of UAVs that share altitude layers (docs/model.md section 2, "Altitude layers and
// separation"): every control tick, each pair of flying UAVs whose straight-line motion brings them
// within the protected distance inside the look-ahead horizon steers apart horizontally.
//
// Pairs are found through a uniform grid of cells as wide as the farthest two UAVs can close in
// the horizon, so the cost grows linearly with the fleet (a sort of the cells, then a look at the
// nine cells around each UAV), not with the square of it. That search runs every few calls; it
// keeps the pairs that could come into conflict before the next one, with margins for how far the
// motion can change meanwhile, and every call resolves just those pairs with the current motion.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace uavsim::engine {

struct SeparationSpec {
  double horizontal_m = 5.0;      ///< protected radius around each UAV, horizontally [m]
  double vertical_m = 1.0;        ///< half-height of the protected zone: half a layer [m]
  double horizon_s = 5.0;         ///< conflicts are predicted this far ahead [s]
  double max_closing_mps = 50.0;  ///< bounds the relative speed of two UAVs: sizes the cells [m/s]
  double max_avoid_mps = 10.0;    ///< largest steering velocity given to one UAV [m/s]
  double call_dt_s = 1.0 / 48.0;  ///< time between two Steer calls: one control tick [s]
  int search_every = 4;           ///< the grid search runs at every this many-th call
};

/// One flying UAV as the separation rule sees it.
struct SeparationInput {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  bool flying = false;   ///< motors running; others are left out
  bool yields = false;   ///< steers aside; false: keeps its course (a vertical leg over a panel)
};

/// Horizontal steering velocities [m/s], one per input, zero for a UAV in no conflict. Each
/// conflicting pair shares the manoeuvre between the UAVs that yield (half each, or all of it for
/// the one that yields alone). Deterministic: the same inputs give the same outputs bit for bit.
class Separation {
 public:
  explicit Separation(const SeparationSpec& spec = {});

  const std::vector<Eigen::Vector2d>& Steer(const std::vector<SeparationInput>& uavs);
  /// Conflicting pairs found by the last Steer call.
  int conflicts() const { return conflicts_; }
  /// Pairs the last grid search kept, to be resolved at every call until the next search.
  int watched() const { return static_cast<int>(watched_.size()); }

 private:
  /// How near a pair may pass and still count, and over how long a look-ahead.
  struct Zone {
    double horizontal_m;
    double vertical_m;
    double horizon_s;
  };
  /// The closest approach of a and b within the zone's horizon and height: the miss vector and
  /// the time to it, or no value when they stay outside the zone's radius.
  struct Approach {
    Eigen::Vector2d miss;
    Eigen::Vector2d relative_velocity;
    double t_s;
  };
  std::optional<Approach> Closest(const SeparationInput& a, const SeparationInput& b, const Zone& zone) const;
  void Search(const std::vector<SeparationInput>& uavs);
  void Resolve(int a, int b, const std::vector<SeparationInput>& uavs);

  SeparationSpec spec_;
  double cell_m_ = 0.0;
  Zone conflict_;  // the protected zone itself
  Zone watch_;     // the zone widened by what the motion can change between two searches
  std::int64_t calls_ = 0;
  std::vector<std::pair<std::int64_t, int>> cells_;  // (cell key, UAV), sorted
  std::vector<std::pair<int, int>> watched_;         // (a, b), a < b, in the order they add up
  std::vector<Eigen::Vector2d> steer_;
  int conflicts_ = 0;
};

}  // namespace uavsim::engine
