// What the battery gives for the rotors' aerodynamic power (docs/model.md section 6,
// "Drivetrain"): the power model is the air's side of the propellers; motors, ESCs and
// propellers lose some of what the battery gives them, and the avionics, the payload and the
// camera draw besides, in flight.
#pragma once

namespace uavsim::vehicles {

struct Drivetrain {
  double efficiency = 1.0;  ///< motor x ESC x propeller, (0, 1]; 1: the paper's lossless drive
  double payload_w = 0.0;   ///< avionics, payload and camera in flight [W]

  /// The battery's power [W] for `aero_w` of rotor power: aero_w / efficiency + payload_w. The
  /// paper's drivetrain (1, 0 W) gives aero_w itself, to the bit.
  double Electrical(double aero_w) const { return aero_w / efficiency + payload_w; }
};

}  // namespace uavsim::vehicles
