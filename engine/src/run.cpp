#include "uavsim/engine/run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

/// A file that appears under its final name only once it is complete.
class AtomicFile {
 public:
  explicit AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    file_ = std::fopen(tmp_.c_str(), "wb");
    if (!file_) throw std::runtime_error("cannot write " + tmp_.string());
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  }
  ~AtomicFile() {
    if (file_) {
      std::fclose(file_);
      std::error_code ignored;
      fs::remove(tmp_, ignored);  // never committed: leave no partial file behind
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  void Commit() {
    const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
    std::fclose(file_);
    file_ = nullptr;
    if (!ok) throw std::runtime_error("cannot write " + tmp_.string());
    fs::rename(tmp_, path_);
  }

 private:
  fs::path path_;
  fs::path tmp_;
  std::FILE* file_ = nullptr;
};

void WriteText(const fs::path& path, const std::string& text) {
  AtomicFile file(path);
  std::fwrite(text.data(), 1, text.size(), file.get());
  file.Commit();
}

// Rounds to the printed 3 decimals first so that a tiny negative prints as 0.000, not -0.000.
double Mm(double x) { return std::round(x * 1e3) * 1e-3 + 0.0; }

void WriteTelemetryRows(std::FILE* out, const Simulation& sim) {
  const double t = sim.time_s();
  for (const UavState& u : sim.uavs()) {
    const auto& p = u.body.p_W;
    const auto& v = u.body.v_W;
    std::fprintf(out, "%.3f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.6f,%s\n", t, u.id,
                 Mm(p.x()), Mm(p.y()), Mm(p.z()), Mm(v.x()), Mm(v.y()), Mm(v.z()), Mm(v.norm()),
                 Mm(u.thrust_n), Mm(u.power_w), Mm(u.battery.energy_j), u.battery.state_of_charge(), ModeName(u.mode).data());
  }
}

nlohmann::ordered_json Summary(const Simulation& sim, const RunOptions& options, double wall_s) {
  using nlohmann::ordered_json;
  const Scenario& s = sim.scenario();
  ordered_json j;
  j["scenario"] = s.name;
  j["seed"] = s.seed;
  j["policy"] = options.policy;
  j["sim_time_s"] = sim.time_s();
  j["wall_time_s"] = wall_s;
  j["realtime_factor"] = wall_s > 0.0 ? sim.time_s() / wall_s : 0.0;
  j["physics_steps"] = sim.tick();
  j["uavs_alive"] = sim.uavs_alive();
  j["first_death_s"] = sim.first_death_s() >= 0.0 ? ordered_json(sim.first_death_s()) : ordered_json(nullptr);
  j["uav_collisions"] = sim.uav_collisions();
  ordered_json faults = ordered_json::array();
  for (const NumericalFault& f : sim.numerical_faults()) {
    faults.push_back({{"t_s", f.t_s}, {"uav", f.uav}, {"what", f.what}});
  }
  j["numerical_faults"] = faults;
  const vehicles::RotorPowerModel& pm = sim.power_model();
  j["power_model"] = {{"preset", s.power.preset},
                      {"thrust_coupled", s.thrust_coupled_power},
                      {"weight_n", pm.weight_n()},
                      {"induced_velocity_mps", pm.induced_velocity_mps()},
                      {"hover_w", pm.HoverPower()},
                      {"cruise_w", pm.Power(s.cruise_speed_mps)},
                      {"minimum_power_speed_mps", pm.MinimumPowerSpeed()}};
  ordered_json uavs = ordered_json::array();
  for (const UavState& u : sim.uavs()) {
    uavs.push_back({{"id", u.id},
                    {"mode", ModeName(u.mode)},
                    {"energy_j", u.battery.energy_j},
                    {"soc", u.battery.state_of_charge()},
                    {"distance_m", u.distance_m},
                    {"death_time_s", u.death_time_s >= 0.0 ? ordered_json(u.death_time_s) : ordered_json(nullptr)}});
  }
  j["uavs"] = uavs;
  return j;
}

}  // namespace

RunResult RunToFolder(const Scenario& scenario, const RunOptions& options, const ProgressFn& progress) {
  fs::create_directories(options.out_dir);
  const auto wall_start = std::chrono::steady_clock::now();

  Simulation sim(scenario);
  const double duration = options.duration_s > 0.0 ? options.duration_s : scenario.plan.duration_s();
  AtomicFile telemetry(options.out_dir / "telemetry.csv");
  std::fprintf(telemetry.get(), "%s\n", kTelemetryHeader);
  WriteTelemetryRows(telemetry.get(), sim);
  const std::int64_t end_tick =
      static_cast<std::int64_t>(std::floor(duration * scenario.simulation.physics_hz + 1e-9));
  const int per_second = scenario.simulation.physics_hz;
  while (sim.tick() < end_tick) {
    sim.Step();
    if (sim.TelemetryDue()) WriteTelemetryRows(telemetry.get(), sim);
    if (progress && sim.tick() % per_second == 0) progress(sim);
  }
  telemetry.Commit();

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  WriteText(options.out_dir / "scenario.toml", scenario.resolved_toml);
  WriteText(options.out_dir / "summary.json", Summary(sim, options, wall_s).dump(2) + "\n");
  return {sim.time_s(), wall_s, sim.uavs_alive()};
}

}  // namespace uavsim::engine
