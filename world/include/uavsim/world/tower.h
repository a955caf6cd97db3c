// Towers: ground-mounted infrastructure with charging panels on top (paper §II-A; docs/model.md
// section 2, "Towers").
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace uavsim::world {

struct TowerSpec {
  int id = 0;
  Eigen::Vector2d base_xy_m = Eigen::Vector2d::Zero();  ///< foot of the tower [m]
  double height_m = 0.0;                                ///< top of the mast [m]
  double mast_width_m = 0.0;                            ///< square mast side [m]
  int panels = 0;                                       ///< charging panels H_i
  double panel_size_m = 0.0;                            ///< side of a square panel [m]
  double tx_power_w = 0.0;                              ///< P_tx,i [W]
  double eta_t = 0.0;                                   ///< tower-side efficiency eta_T,i
  /// A panel's link to a landed UAV [Mbit/s]; absent: uploads take no time (the paper).
  std::optional<double> upload_mbps;

  /// Centre of the top face of panel `k` [m]; panels sit side by side along x on the mast top.
  Eigen::Vector3d PanelTop(int k) const;
  /// Thickness of a panel slab [m].
  static constexpr double kPanelThicknessM = 0.1;
};

}  // namespace uavsim::world
