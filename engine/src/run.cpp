#include "uavsim/engine/run.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state_json.h"

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

void WriteTelemetryRows(std::FILE* out, const Simulation& sim) {
  for (const UavState& u : sim.uavs()) {
    records::WriteRow(out, records::TelemetryRow{.t_s = sim.time_s(),
                                                 .uav = u.id,
                                                 .p_W = u.body.p_W,
                                                 .v_W = u.body.v_W,
                                                 .thrust_n = u.thrust_n,
                                                 .power_w = u.power_w,
                                                 .energy_j = u.battery.energy_j,
                                                 .soc = u.battery.state_of_charge(),
                                                 .mode = ModeName(u.mode),
                                                 .voltage_v = u.battery.voltage_v,
                                                 .current_a = u.battery.current_a});
  }
}

void WriteTowerRows(std::FILE* out, const Simulation& sim) {
  std::vector<int> queued(sim.towers().size(), 0);
  for (const UavState& u : sim.uavs()) {
    if (u.trip.phase == TripPhase::kOnPanel) queued[u.trip.tower] += u.buffer_frames;
  }
  for (const TowerState& t : sim.towers()) {
    records::WriteRow(out, records::TowerRow{sim.time_s(), t.id, t.frames, t.contents, queued[t.id]});
  }
}

void WriteRecords(const Simulation& sim, const fs::path& dir, bool dump_states) {
  const Scenario& s = sim.scenario();
  records::AtomicFile decisions(dir / records::kDecisionsCsv);
  std::fprintf(decisions.get(), "%s\n", records::kDecisionsHeader);
  for (const DecisionRecord& d : sim.decisions()) {
    // One row per UAV: the tower it was matched to, or -1.
    for (const UavState& u : sim.uavs()) {
      int tower = -1;
      for (const scheduler::Assignment& a : d.decision.matching) {
        if (a.uav == u.id) tower = a.tower;
      }
      records::WriteRow(decisions.get(), records::DecisionRow{.epoch = d.epoch + 1,
                                                              .t_s = d.t_s,
                                                              .uav = u.id,
                                                              .tower = tower,
                                                              .reward = d.decision.reward,
                                                              .r_data = d.decision.r_data,
                                                              .r_power = d.decision.r_power,
                                                              .solver = d.decision.solver,
                                                              .nodes = static_cast<long long>(d.decision.nodes),
                                                              .gap = d.decision.gap,
                                                              .decide_wall_s = d.wall_s});
    }
  }
  decisions.Commit();

  records::AtomicFile events(dir / records::kEventsCsv);
  std::fprintf(events.get(), "%s\n", records::kEventsHeader);
  for (size_t k = 0; k < sim.region_history().size(); ++k) {
    const auto& states = sim.region_history()[k];
    for (size_t r = 0; r < states.size(); ++r) {
      records::WriteRow(events.get(), records::EventRow{static_cast<int>(k + 1), k * s.plan.epoch_s, static_cast<int>(r),
                                                        s.map.RegionCentre(static_cast<int>(r)), states[r]});
    }
  }
  events.Commit();

  records::AtomicFile contents(dir / records::kContentsCsv);
  std::fprintf(contents.get(), "%s\n", records::kContentsHeader);
  for (const world::Content& c : sim.contents()) {
    records::WriteRow(contents.get(), records::Capture{c.id, c.uav, c.region, c.state, c.t_s, c.frames, c.p_W, c.q_WB, c.tower},
                      c.delivered_t_s);
  }
  contents.Commit();

  records::AtomicFile predictions(dir / records::kPredictionsCsv);
  std::fprintf(predictions.get(), "%s\n", records::kPredictionsHeader);
  for (const PredictionError& e : sim.prediction_errors()) {
    records::WriteRow(predictions.get(),
                      records::PredictionRow{e.epoch + 1, e.uav, e.scheduled, e.predicted_j, e.realised_j, e.capacity_j});
  }
  predictions.Commit();

  if (dump_states) {
    fs::create_directories(dir / "states");
    for (const DecisionRecord& d : sim.decisions()) {
      records::WriteTextAtomically(dir / "states" / ("epoch_" + std::to_string(d.epoch + 1) + ".json"),
                scheduler::StateToJson(d.state) + "\n");
    }
  }
}

/// Everything written to `from` so far, into `to` through an AtomicFile; `from` stays where it was
/// for what is written next. `from` is a temporary file: one that could not keep every row (a
/// full temporary folder) is a WriteError, not a truncated `to`.
void CopyInto(std::FILE* from, const fs::path& to) {
  errno = 0;
  if (std::fflush(from) != 0 || std::ferror(from)) {
    throw records::WriteError("cannot keep the records of " + to.filename().string() +
                              " in a temporary file: " + std::strerror(errno != 0 ? errno : EIO) +
                              " (the temporary folder, " + fs::temp_directory_path().string() + ")");
  }
  const long end = std::ftell(from);
  std::rewind(from);
  records::AtomicFile out(to);
  char chunk[1 << 16];
  for (long left = end; left > 0;) {
    const std::size_t n = std::fread(chunk, 1, std::min<long>(left, sizeof chunk), from);
    if (n == 0) throw records::WriteError("cannot read back the temporary records of " + to.string());
    std::fwrite(chunk, 1, n, out.get());  // a failed write is reported by Commit, with its reason
    left -= static_cast<long>(n);
  }
  std::fseek(from, end, SEEK_SET);
  out.Commit();
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

/// summary.json's "power_model": the figures the run's power model derived.
nlohmann::ordered_json PowerModelJson(const Simulation& sim) {
  const Scenario& s = sim.scenario();
  const vehicles::RotorPowerModel& pm = sim.power_model();
  return {{"preset", s.power.preset},
          {"thrust_coupled", s.thrust_coupled_power},
          {"weight_n", pm.weight_n()},
          {"induced_velocity_mps", pm.induced_velocity_mps()},
          {"hover_w", pm.HoverPower()},
          {"cruise_w", pm.Power(s.cruise_speed_mps)},
          {"minimum_power_speed_mps", pm.MinimumPowerSpeed()}};
}

/// summary.json's "uavs": each UAV at the end.
nlohmann::ordered_json UavsJson(const Simulation& sim) {
  using nlohmann::ordered_json;
  ordered_json uavs = ordered_json::array();
  for (const UavState& u : sim.uavs()) {
    const bool dead = u.death_cause != DeathCause::kNone;
    uavs.push_back({{"id", u.id},
                    {"mode", ModeName(u.mode)},
                    {"energy_j", u.battery.energy_j},
                    {"soc", u.battery.state_of_charge()},
                    {"distance_m", u.distance_m},
                    {"charging_sessions", u.charging_sessions},
                    {"charged_j", u.charged_j},
                    {"buffer_frames", u.buffer_frames},
                    {"death_time_s", u.death_time_s >= 0.0 ? ordered_json(u.death_time_s) : ordered_json(nullptr)},
                    {"death_cause", dead ? ordered_json(DeathCauseName(u.death_cause)) : ordered_json(nullptr)},
                    {"struck", u.struck.empty() ? ordered_json(nullptr) : ordered_json(u.struck)},
                    {"impact_speed_mps", u.struck.empty() ? ordered_json(nullptr) : ordered_json(u.impact_speed_mps)}});
  }
  return uavs;
}

/// summary.json's "prediction_error": how far each epoch's predicted end-of-epoch energies were
/// from the flights', as fractions of the capacity, for the UAVs sent to a tower and the others.
nlohmann::ordered_json PredictionErrorJson(const Simulation& sim) {
  nlohmann::ordered_json j;
  for (const bool scheduled : {true, false}) {
    std::vector<double> abs_errors;
    for (const PredictionError& e : sim.prediction_errors()) {
      if (e.scheduled == scheduled) abs_errors.push_back(std::abs(e.fraction()));
    }
    std::sort(abs_errors.begin(), abs_errors.end());
    nlohmann::ordered_json part;
    part["uav_epochs"] = abs_errors.size();
    if (abs_errors.empty()) {
      part["median_abs_fraction"] = nullptr;
      part["max_abs_fraction"] = nullptr;
    } else {
      const size_t n = abs_errors.size();
      part["median_abs_fraction"] = n % 2 ? abs_errors[n / 2] : 0.5 * (abs_errors[n / 2 - 1] + abs_errors[n / 2]);
      part["max_abs_fraction"] = abs_errors.back();
    }
    j[scheduled ? "scheduled" : "unscheduled"] = part;
  }
  return j;
}

nlohmann::ordered_json SummaryOf(const Simulation& sim, double wall_s) {
  using nlohmann::ordered_json;
  const Scenario& s = sim.scenario();
  ordered_json j;
  j["scenario"] = s.name;
  j["seed"] = s.seed;
  j["policy"] = s.scheduling.policy;
  j["epsilon"] = s.scheduling.epsilon ? ordered_json(*s.scheduling.epsilon) : ordered_json(nullptr);
  j["reward"] = scheduler::RewardName(s.scheduling.reward);
  j["sim_time_s"] = sim.time_s();
  j["wall_time_s"] = wall_s;
  j["realtime_factor"] = wall_s > 0.0 ? sim.time_s() / wall_s : 0.0;
  j["physics_steps"] = sim.tick();
  j["uavs_alive"] = sim.uavs_alive();
  j["first_death_s"] = sim.first_death_s() >= 0.0 ? ordered_json(sim.first_death_s()) : ordered_json(nullptr);
  ordered_json deaths = ordered_json::object();
  for (const DeathCause cause : kDeathCauses) deaths[std::string(DeathCauseName(cause))] = sim.deaths(cause);
  j["deaths_by_cause"] = deaths;
  j["emergency_landings"] = sim.emergency_landings();

  std::vector<double> rewards;
  for (const DecisionRecord& d : sim.decisions()) rewards.push_back(d.decision.reward);
  j["time_average_reward"] = Mean(rewards);
  j["time_average_objective"] = Mean(sim.epoch_objectives());
  j["epoch_objectives"] = sim.epoch_objectives();
  std::vector<double> frames;
  ordered_json tower_frames = ordered_json::array(), tower_contents = ordered_json::array();
  for (const TowerState& t : sim.towers()) {
    frames.push_back(t.frames);
    tower_frames.push_back(t.frames);
    tower_contents.push_back(t.contents);
  }
  j["jain_index"] = scheduler::JainIndex(frames);
  std::vector<double> soc;
  for (const UavState& u : sim.uavs()) soc.push_back(u.mode == FlightMode::kDead ? 0.0 : u.battery.state_of_charge());
  j["mean_soc"] = Mean(soc);
  j["tower_frames"] = tower_frames;
  j["tower_contents"] = tower_contents;
  long frames_generated = 0, frames_delivered = 0, delivered = 0;
  for (const world::Content& c : sim.contents()) {
    frames_generated += c.frames;
    if (c.tower >= 0) {
      frames_delivered += c.frames;
      ++delivered;
    }
  }
  j["contents_generated"] = sim.contents().size();
  j["contents_delivered"] = delivered;
  j["frames_generated"] = frames_generated;
  j["frames_delivered"] = frames_delivered;
  j["bytes_delivered"] = static_cast<double>(frames_delivered) * s.content.bytes_per_frame;
  j["uav_collisions"] = sim.uav_collisions().size();
  ordered_json collisions = ordered_json::array();
  for (const UavCollision& c : sim.uav_collisions()) {
    collisions.push_back({{"t_s", c.t_s}, {"uavs", {c.uav_a, c.uav_b}}});
  }
  j["uav_collision_events"] = collisions;
  j["separation_conflicts"] = sim.separation_conflicts();
  ordered_json faults = ordered_json::array();
  for (const NumericalFault& f : sim.numerical_faults()) {
    faults.push_back({{"t_s", f.t_s}, {"uav", f.uav}, {"what", f.what}});
  }
  j["numerical_faults"] = faults;
  ordered_json stalls = ordered_json::array();
  for (const HeadwindStall& h : sim.headwind_stalls()) {
    stalls.push_back({{"t_s", h.t_s}, {"uav", h.uav}, {"distance_m", h.distance_m},
                      {"wind_mps", {h.wind_W.x(), h.wind_W.y(), h.wind_W.z()}}});
  }
  j["headwind_stalls"] = stalls;
  j["prediction_error"] = PredictionErrorJson(sim);
  j["power_model"] = PowerModelJson(sim);
  j["uavs"] = UavsJson(sim);
  return j;
}

}  // namespace

std::string SummaryJson(const Simulation& sim, double wall_s) { return SummaryOf(sim, wall_s).dump(2) + "\n"; }

RunLog::RunLog(const Simulation& sim)
    : telemetry_(std::tmpfile()),
      towers_(std::tmpfile()),
      towers_every_(std::max<std::int64_t>(
          1, std::llround(sim.scenario().tower_record_period_s * sim.scenario().simulation.physics_hz))) {
  if (telemetry_ == nullptr || towers_ == nullptr) {
    throw std::runtime_error(std::string("cannot make a temporary file for the run's records (") +
                             std::strerror(errno) + ")");
  }
  std::fprintf(telemetry_, "%s\n", records::kTelemetryHeader);
  std::fprintf(towers_, "%s\n", records::kTowersHeader);
  WriteTelemetryRows(telemetry_, sim);
  WriteTowerRows(towers_, sim);
}

RunLog::~RunLog() {
  if (telemetry_ != nullptr) std::fclose(telemetry_);
  if (towers_ != nullptr) std::fclose(towers_);
}

void RunLog::Observe(const Simulation& sim) {
  if (sim.TelemetryDue()) WriteTelemetryRows(telemetry_, sim);
  if (sim.tick() % towers_every_ == 0) WriteTowerRows(towers_, sim);
}

double RunLog::Write(const Simulation& sim, const fs::path& out_dir, bool dump_states,
                     std::chrono::steady_clock::time_point started, const std::vector<RunRecorder*>& recorders) const {
  records::MarkIncomplete(out_dir, "run");
  CopyInto(telemetry_, out_dir / records::kTelemetryCsv);
  CopyInto(towers_, out_dir / records::kTowersCsv);
  WriteRecords(sim, out_dir, dump_states);
  RunRecorder::SummaryEntries recorded;
  for (RunRecorder* recorder : recorders) {
    for (auto& entry : recorder->Finish(sim, out_dir)) recorded.push_back(std::move(entry));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  records::WriteTextAtomically(out_dir / "scenario.toml", sim.scenario().resolved_toml);
  nlohmann::ordered_json summary = SummaryOf(sim, wall_s);
  for (const auto& [name, value] : recorded) summary[name] = value;
  records::WriteTextAtomically(out_dir / records::kSummaryJson, summary.dump(2) + "\n");
  records::ClearIncomplete(out_dir);
  return wall_s;
}

RunResult RunToFolder(const Scenario& scenario, const RunOptions& options, const ProgressFn& progress) {
  const auto wall_start = std::chrono::steady_clock::now();

  Simulation sim(scenario);
  const double duration = options.duration_s > 0.0 ? options.duration_s : scenario.plan.duration_s();
  RunLog log(sim);
  const SimulationSpec& spec = scenario.simulation;
  const std::int64_t end_tick = sim.TickAt(duration);
  for (RunRecorder* recorder : options.recorders) recorder->Observe(sim);
  while (sim.tick() < end_tick) {
    sim.Step();
    for (RunRecorder* recorder : options.recorders) recorder->Observe(sim);
    log.Observe(sim);
    if (progress && sim.tick() % spec.physics_hz == 0) progress(sim);
  }
  const double wall_s = log.Write(sim, options.out_dir, options.dump_states, wall_start, options.recorders);
  return {sim.time_s(), wall_s, sim.uavs_alive(), DeathsText(sim)};
}

}  // namespace uavsim::engine
