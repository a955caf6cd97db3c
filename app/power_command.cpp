// `uavsim power`: the rotary-wing power model as CSV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "uavsim/vehicles/rotor_power_model.h"

namespace uavsim::app {
namespace {

struct SpeedRange {
  double from = 0.0, to = 30.0, step = 1.0;
};

SpeedRange ParseSpeeds(const std::string& text) {
  SpeedRange r;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &r.from, &r.to, &r.step, &extra) != 3 ||
      !(r.from >= 0.0) || !(r.to >= r.from) || !(r.step > 0.0) || (r.to - r.from) / r.step > 1e6) {
    throw UsageError("--speeds " + text +
                     ": expected A:B:STEP with 0 <= A <= B, STEP > 0 and at most 1e6 rows (m/s)");
  }
  return r;
}

void Power(const std::string& preset, const std::string& speeds,
           const std::vector<std::string>& sets) {
  std::vector<std::string> all = sets;
  if (!preset.empty()) {
    const std::vector<std::string> names = vehicles::RotorPowerPresetNames();
    if (std::find(names.begin(), names.end(), preset) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw UsageError("--preset " + preset + ": unknown power preset; allowed: " + list);
    }
    all.push_back("power.preset=" + preset);
  }
  const engine::Scenario s = LoadScenario("", all, std::nullopt);
  const double weight_n = s.airframe.mass_kg * s.simulation.gravity_mps2;
  const vehicles::RotorPowerModel model(s.power, weight_n);
  const SpeedRange r = ParseSpeeds(speeds);
  std::printf("speed_mps,power_w\n");
  const long rows = static_cast<long>((r.to - r.from) / r.step + 1e-9);
  for (long i = 0; i <= rows; ++i) {
    const double v = r.from + static_cast<double>(i) * r.step;
    // Thrust-coupled: steady level flight needs thrust balancing weight and the airframe's drag.
    const double drag_n = s.airframe.Drag(Eigen::Vector3d(v, 0.0, 0.0)).norm();
    const double p = s.thrust_coupled_power ? model.PowerAtThrust(v, std::hypot(weight_n, drag_n))
                                            : model.Power(v);
    std::printf("%.6g,%.6f\n", v, p);
  }
  return;
}

struct PowerArgs {
  std::string preset;
  std::string speeds = "0:30:1";
  std::vector<std::string> sets;
};

}  // namespace

void AddPowerCommand(CLI::App& app) {
  auto args = std::make_shared<PowerArgs>();
  PowerArgs& a = *args;
  CLI::App* power_cmd =
      app.add_subcommand("power", "Print the rotary-wing power model as CSV speed_mps,power_w");
  power_cmd->add_option(
      "--preset", a.preset,
      "Parameter preset: default, paper-printed, zeng2019 (default: the scenario's)");
  power_cmd->add_option("--speeds", a.speeds, "Speeds A:B:STEP in m/s")->capture_default_str();
  power_cmd->add_option("--set", a.sets,
                        "Override a scenario key, e.g. --set power.thrust_coupled=true "
                        "(level flight: thrust balances weight and drag)");
  power_cmd->callback([args] { Power(args->preset, args->speeds, args->sets); });
}

}  // namespace uavsim::app
