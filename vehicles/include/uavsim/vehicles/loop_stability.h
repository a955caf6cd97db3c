// Whether the flight controller's cascade is stable at its control rate: the loops linearised
// about hover on one horizontal axis, the command held over a control tick's physics steps as the
// simulation steps them, motor lag included (docs/model.md section 4, "Stability").
#pragma once

#include <string_view>

#include "uavsim/vehicles/flight_controller.h"

namespace uavsim::vehicles {

/// The cascade's loops from the inside out; each closes around the ones before it.
enum class Loop { kRate, kAttitude, kVelocity, kVelocityIntegral, kPosition };
inline constexpr int kLoopCount = 5;

/// The gain that closes `loop`, as its `[controller]` key names it ("rate_gain", ...).
std::string_view GainName(Loop loop);

/// The rates the loops run at.
struct LoopTiming {
  double control_dt_s = 0.0;
  double physics_dt_s = 0.0;  ///< divides control_dt_s
  double motor_time_constant_s = 0.0;
};

/// The largest eigenvalue magnitude of one control tick's map of the cascade closed up to `loop`,
/// with the gains of the loops outside it zero: below 1 the loops up to `loop` are stable.
double SpectralRadius(const ControllerSpec& spec, Loop loop, const LoopTiming& timing);

struct StabilityCheck {
  bool stable = true;
  Loop loop = Loop::kRate;  ///< when unstable: the innermost loop that is
  double gain = 0.0;        ///< that loop's gain as given
  double bound = 0.0;       ///< the gain below which that loop is stable, the inner gains as given
  double spectral_radius = 0.0;  ///< of the cascade closed up to that loop
};

/// Closes the loops one by one from the inside and reports the first that is unstable.
StabilityCheck CheckStability(const ControllerSpec& spec, const LoopTiming& timing);

}  // namespace uavsim::vehicles
