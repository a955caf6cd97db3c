// The Python module `uavsim` (docs/python.md): the core simulator stepped from Python, its fleet
// and towers as numpy arrays, the scheduler's state and decisions as the dicts of their JSON
// formats. The GIL is released while the simulation steps.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scheduling_core.h"
#include "uavsim/engine/data_dir.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/simulation.h"
#include "uavsim/pipeline/dataset_run.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state_json.h"

namespace py = pybind11;

namespace uavsim::python {
namespace {

/// A Python value as the TOML text of a `--set` value: numbers, booleans, strings and lists.
std::string TomlText(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return std::to_string(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::isinstance<py::str>(value)) {
    // A TOML basic string is a JSON string.
    return py::module_::import("json").attr("dumps")(value).cast<std::string>();
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string text = "[";
    for (const py::handle& item : value) text += (text.size() > 1 ? ", " : "") + TomlText(item);
    return text + "]";
  }
  if (py::isinstance<py::dict>(value)) {  // an inline table: an entry of [[sensors]]
    std::string text = "{";
    for (const auto& [key, item] : value.cast<py::dict>()) {
      text += (text.size() > 1 ? ", " : "") + py::str(key).cast<std::string>() + " = " + TomlText(item);
    }
    return text + "}";
  }
  throw py::value_error("overrides: " + py::repr(value).cast<std::string>() +
                        " is not a number, boolean, string, list or dict");
}

/// `overrides` as `--set` overrides.
std::vector<engine::ScenarioOverride> Overrides(const py::dict& overrides) {
  std::vector<engine::ScenarioOverride> sets;
  for (const auto& [key, value] : overrides) {
    const std::string name = py::str(key);
    sets.push_back({name, TomlText(value), "overrides[\"" + name + "\"]"});
  }
  return sets;
}

engine::ScenarioOverride SeedOverride(std::int64_t seed) {
  return {"scenario.seed", std::to_string(seed), "seed=" + std::to_string(seed)};
}

/// json.loads(text): a Python dict of one of the documented JSON formats.
py::object FromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::string ToJson(const py::object& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

/// A float64 array of `rows` x `cols` (cols 0: a vector), filled by `at(row, col)`.
template <typename At>
py::array_t<double> Doubles(std::size_t rows, std::size_t cols, At at) {
  const auto n_rows = static_cast<py::ssize_t>(rows), n_cols = static_cast<py::ssize_t>(cols);
  py::array_t<double> a = cols == 0 ? py::array_t<double>({n_rows}) : py::array_t<double>({n_rows, n_cols});
  double* data = a.mutable_data();
  const std::size_t width = cols == 0 ? 1 : cols;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < width; ++c) data[r * width + c] = at(r, c);
  }
  return a;
}

template <typename T, typename At>
py::array_t<T> Column(std::size_t rows, At at) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows)});
  T* data = a.mutable_data();
  for (std::size_t r = 0; r < rows; ++r) data[r] = at(r);
  return a;
}

/// A policy written in Python: `decide(state) -> matching`, the state the dict of its JSON format,
/// the matching a list of {"uav": id, "tower": id}, checked and scored as ExternalPolicy says.
class CallablePolicy : public scheduler::ExternalPolicy {
 public:
  CallablePolicy(py::object decide, double epsilon, scheduler::RewardKind reward)
      : ExternalPolicy("python", epsilon, reward), decide_(std::move(decide)) {}
  ~CallablePolicy() override {
    py::gil_scoped_acquire gil;
    decide_ = py::object();
  }

 private:
  std::vector<scheduler::Assignment> Match(const scheduler::State& state, int epoch) override {
    py::gil_scoped_acquire gil;  // the simulation steps with the GIL released
    const py::object result = decide_(FromJson(scheduler::StateToJson(state, -1)));
    std::vector<scheduler::Assignment> matching;
    try {
      for (const py::handle& pair : result) {
        matching.push_back({pair["uav"].cast<int>(), pair["tower"].cast<int>()});
      }
    } catch (const py::error_already_set&) {
      throw py::value_error("epoch " + std::to_string(epoch) + ": the policy returned " +
                            py::repr(result).cast<std::string>() +
                            "; expected a list of {\"uav\": id, \"tower\": id}");
    } catch (const py::cast_error&) {
      throw py::value_error("epoch " + std::to_string(epoch) + ": the policy returned " +
                            py::repr(result).cast<std::string>() + "; ids must be integers");
    }
    return matching;
  }

  py::object decide_;
};

/// What Simulation.render draws with, made at its first call: the assets, an OSMesa backend and
/// the scene of the epoch under way, the scene the run's dataset draws that epoch's frames in.
class CameraRenderer {
 public:
  explicit CameraRenderer(const engine::Scenario& scenario)
      : request_(pipeline::DatasetRequestOf(scenario)),
        assets_(engine::AssetsDir()),
        backend_(assets_),
        builder_(assets_) {}

  /// `camera` carried by UAV `uav` of `sim` now, the other UAVs as the dataset draws them (level
  /// and heading east; dead ones left out).
  render::Frame Render(const engine::Simulation& sim, int uav, const sensors::Camera& camera,
                       const render::Channels& channels) {
    const int epoch = std::max(static_cast<int>(sim.region_history().size()) - 1, 0);
    if (epoch != scene_epoch_) {
      request_.region_history = sim.region_history();
      if (request_.region_history.empty()) request_.region_history.push_back(sim.region_states());
      backend_.SetScene(render::ContentScene(request_, builder_, epoch));
      scene_epoch_ = epoch;
    }
    std::vector<render::UavPose> others;
    for (const engine::UavState& u : sim.uavs()) {
      if (u.id != uav && u.mode != engine::FlightMode::kDead) others.push_back({u.body.p_W, Eigen::Quaterniond::Identity()});
    }
    const engine::UavState& carrier = sim.uavs()[static_cast<std::size_t>(uav)];
    render::Frame frame;
    render::DrawCarried(backend_, camera, carrier.body.p_W, carrier.body.q_WB, sim.time_s(), std::move(others),
                        request_.hour, channels, &frame);
    return frame;
  }

 private:
  render::DatasetRequest request_;
  render::AssetLibrary assets_;
  render::OsMesaBackend backend_;
  render::SceneBuilder builder_;
  int scene_epoch_ = -1;
};

/// One simulation of a scenario, stepped from Python.
class Simulation {
 public:
  /// `policy`: None (the scenario's), a policy's name, or a callable decide(state) -> matching.
  Simulation(const std::string& scenario, const py::dict& overrides, std::optional<std::int64_t> seed,
             const py::object& policy, int threads) {
    std::vector<engine::ScenarioOverride> sets = Overrides(overrides);
    if (seed) sets.push_back(SeedOverride(*seed));
    if (py::isinstance<py::str>(policy)) {
      const std::string name = policy.cast<std::string>();
      sets.push_back({"scheduler.policy", name, "policy=\"" + name + "\""});
    } else if (!policy.is_none() && !PyCallable_Check(policy.ptr())) {
      throw py::value_error("policy=" + py::repr(policy).cast<std::string>() +
                            "; allowed: None, a policy's name, or a callable decide(state) -> matching");
    }
    try {
      scenario_ = engine::LoadScenarioArgument(scenario, sets);
    } catch (const engine::ScenarioError& e) {
      throw py::value_error(e.what());
    }
    if (!policy.is_none() && !py::isinstance<py::str>(policy)) {
      const double epsilon = scenario_.scheduling.epsilon.value_or(scheduler::kReportEpsilon);
      scenario_.scheduling.policy = "python";  // what summary.json names
      sim_ = std::make_unique<engine::Simulation>(
          scenario_, std::make_unique<CallablePolicy>(policy, epsilon, scenario_.scheduling.reward), threads);
    } else {
      sim_ = std::make_unique<engine::Simulation>(scenario_, threads);
    }
    log_ = std::make_unique<engine::RunLog>(*sim_);
    start_ = std::chrono::steady_clock::now();
  }

  void Step(int n) {
    if (n < 0) throw py::value_error("step: n = " + std::to_string(n) + "; allowed: 0 or more");
    StepTo(sim_->tick() + n);
  }
  void RunUntil(double t_s) { StepTo(sim_->TickAt(t_s)); }
  /// Steps to the end of the epoch under way (or, at an epoch's start, to the end of that one).
  void RunEpoch() {
    const double epoch_s = scenario_.plan.epoch_s;
    const double end = (std::floor(sim_->time_s() / epoch_s + 1e-9) + 1.0) * epoch_s;
    RunUntil(std::min(end, scenario_.plan.duration_s()));
  }
  double time_s() const { return sim_->time_s(); }
  int epoch() const { return std::min(scenario_.plan.EpochAt(sim_->time_s()), scenario_.plan.epochs() - 1); }
  bool done() const { return sim_->time_s() >= scenario_.plan.duration_s() - 1e-9; }

  py::dict Uavs() const {
    const std::vector<engine::UavState>& u = sim_->uavs();
    const std::size_t m = u.size();
    py::dict out;
    out["id"] = Column<std::int32_t>(m, [&](std::size_t j) { return u[j].id; });
    out["xyz"] = Doubles(m, 3, [&](std::size_t j, std::size_t c) { return u[j].body.p_W[static_cast<int>(c)]; });
    out["velocity"] = Doubles(m, 3, [&](std::size_t j, std::size_t c) { return u[j].body.v_W[static_cast<int>(c)]; });
    out["energy_j"] = Doubles(m, 0, [&](std::size_t j, std::size_t) { return u[j].battery.energy_j; });
    out["soc"] = Doubles(m, 0, [&](std::size_t j, std::size_t) { return u[j].battery.state_of_charge(); });
    out["power_w"] = Doubles(m, 0, [&](std::size_t j, std::size_t) { return u[j].power_w; });
    py::list modes;
    for (const engine::UavState& s : u) modes.append(std::string(engine::ModeName(s.mode)));
    out["mode"] = py::module_::import("numpy").attr("array")(modes);
    out["alive"] = Column<bool>(m, [&](std::size_t j) { return engine::Alive(u[j].mode); });
    out["buffer_frames"] = Column<std::int32_t>(m, [&](std::size_t j) { return u[j].buffer_frames; });
    return out;
  }

  py::dict Towers() const {
    const std::vector<engine::TowerState>& t = sim_->towers();
    const std::vector<world::TowerSpec>& spec = scenario_.towers;
    const std::size_t n = t.size();
    py::dict out;
    out["id"] = Column<std::int32_t>(n, [&](std::size_t i) { return t[i].id; });
    out["xyz"] = Doubles(n, 3, [&](std::size_t i, std::size_t c) { return spec[i].PanelTop(0)[static_cast<int>(c)]; });
    out["frames"] = Column<std::int32_t>(n, [&](std::size_t i) { return t[i].frames; });
    out["contents"] = Column<std::int32_t>(n, [&](std::size_t i) { return t[i].contents; });
    out["panels"] = Column<std::int32_t>(n, [&](std::size_t i) { return static_cast<int>(t[i].panel_uav.size()); });
    out["free_panels"] = Column<std::int32_t>(n, [&](std::size_t i) {
      int free = 0;
      for (int uav : t[i].panel_uav) free += uav < 0;
      return free;
    });
    return out;
  }

  /// The scheduler's state for the epoch under way, as docs/scheduler.md's JSON.
  py::object State() const { return FromJson(scheduler::StateToJson(sim_->Snapshot(epoch()), -1)); }
  py::object Summary() const {
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return FromJson(engine::SummaryJson(*sim_, wall_s));
  }
  /// UAV `uav`'s camera now (`camera`: its name, else the first the UAV carries), at its size or
  /// `width` x `height`: an (H, W, 3) uint8 array for "rgb", (H, W) float32 metres for "depth"
  /// (inf: sky), (H, W) uint8 classes for "segmentation"; one output its array, several a dict.
  py::object Render(int uav, std::optional<int> width, std::optional<int> height, const std::vector<std::string>& outputs,
                    const std::optional<std::string>& camera_name) {
    const int m = static_cast<int>(sim_->uavs().size());
    if (uav < 0 || uav >= m) {
      throw py::value_error("render: uav " + std::to_string(uav) + "; allowed: 0 to " + std::to_string(m - 1));
    }
    sensors::Camera camera = CameraOf(uav, camera_name);
    for (const auto& [size, name] : {std::pair{width, "width"}, std::pair{height, "height"}}) {
      if (size && (*size < 8 || *size > 4096)) {
        throw py::value_error(std::string("render: ") + name + " = " + std::to_string(*size) + "; allowed: 8 to 4096");
      }
    }
    camera.width = width.value_or(camera.width);
    camera.height = height.value_or(camera.height);
    if (outputs.empty()) throw py::value_error("render: outputs is empty; allowed: rgb, depth, segmentation");
    std::vector<sensors::Channel> channels;
    for (const std::string& name : outputs) {
      const std::optional<sensors::Channel> c = sensors::ChannelFromName(name);
      if (!c) throw py::value_error("render: output '" + name + "'; allowed: rgb, depth, segmentation");
      channels.push_back(*c);
    }
    render::Frame frame;
    {
      py::gil_scoped_release release;
      if (!renderer_) renderer_ = std::make_unique<CameraRenderer>(scenario_);
      frame = renderer_->Render(*sim_, uav, camera, render::Channels(channels));
    }
    py::dict images;
    const auto h = static_cast<py::ssize_t>(camera.height), w = static_cast<py::ssize_t>(camera.width);
    for (const std::string& name : outputs) {
      if (name == "rgb") {
        images[name.c_str()] = py::array_t<std::uint8_t>({h, w, py::ssize_t{3}}, frame.rgb.rgb.data());
      } else if (name == "depth") {
        images[name.c_str()] = py::array_t<float>({h, w}, frame.depth.depth_m.data());
      } else {
        images[name.c_str()] = py::array_t<std::uint8_t>({h, w}, frame.segmentation.class_id.data());
      }
    }
    return outputs.size() == 1 ? py::object(images[outputs.front().c_str()]) : py::object(images);
  }

  /// The run folder of the run so far, as `uavsim run` writes it; RuntimeError naming the file
  /// when one cannot be written.
  void Write(const std::string& out_dir, bool dump_states) const {
    py::gil_scoped_release release;
    log_->Write(*sim_, out_dir, dump_states, start_);
  }

 private:
  /// Steps to tick `end`, the run's records kept as `uavsim run` keeps them.
  void StepTo(std::int64_t end) {
    py::gil_scoped_release release;
    while (sim_->tick() < end) {
      sim_->Step();
      log_->Observe(*sim_);
    }
  }

  sensors::Camera CameraOf(int uav, const std::optional<std::string>& name) const {
    const std::vector<const sensors::Camera*> carried = sensors::CamerasOf(scenario_.sensors, uav);
    std::string names;
    for (const sensors::Camera* c : carried) {
      if (!name || c->name == *name) return *c;
      names += (names.empty() ? "" : ", ") + c->name;
    }
    if (carried.empty()) throw py::value_error("render: UAV " + std::to_string(uav) + " carries no camera ([[sensors]])");
    throw py::value_error("render: UAV " + std::to_string(uav) + " carries no camera '" + *name + "'; it carries " + names);
  }

  engine::Scenario scenario_;
  std::unique_ptr<engine::Simulation> sim_;
  std::unique_ptr<engine::RunLog> log_;
  std::unique_ptr<CameraRenderer> renderer_;
  std::chrono::steady_clock::time_point start_;
};

/// The scheduling environment's core (scheduling_core.h) with its observation as numpy arrays.
class EnvCore {
 public:
  EnvCore(const std::string& scenario, const py::dict& overrides, bool fast, std::optional<double> epsilon,
          const std::string& reward) {
    const std::vector<engine::ScenarioOverride> sets = Overrides(overrides);
    engine::Scenario first;
    try {
      first = engine::LoadScenarioArgument(scenario, sets);
      reward_ = scheduler::RewardFromName(reward);
    } catch (const engine::ScenarioError& e) {
      throw py::value_error(e.what());
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("reward: ") + e.what());
    }
    if (epsilon && !(*epsilon >= 0.0 && *epsilon <= 1.0)) {
      throw py::value_error("epsilon = " + std::to_string(*epsilon) + "; allowed: [0, 1]");
    }
    epsilon_ = epsilon.value_or(first.scheduling.epsilon.value_or(scheduler::kReportEpsilon));
    default_seed_ = first.seed;
    core_ = std::make_unique<SchedulingCore>(
        [scenario, sets](std::int64_t seed) {
          std::vector<engine::ScenarioOverride> with_seed = sets;
          with_seed.push_back(SeedOverride(seed));
          return engine::LoadScenarioArgument(scenario, with_seed);
        },
        fast, epsilon_, reward_);
    Reset(default_seed_);
  }

  void Reset(std::int64_t seed) {
    py::gil_scoped_release release;
    core_->Reset(seed);
  }

  /// The fixed-shape observation of docs/python.md: M UAVs, N towers.
  py::dict Observe() const {
    const scheduler::State& s = core_->state();
    const std::size_t m = s.uavs.size(), n = s.towers.size();
    py::dict o;
    const auto floats = [](std::size_t rows, std::size_t cols, auto at) {
      py::array_t<float> a = cols == 0 ? py::array_t<float>({static_cast<py::ssize_t>(rows)})
                                       : py::array_t<float>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
      float* data = a.mutable_data();
      const std::size_t width = std::max<std::size_t>(cols, 1);
      for (std::size_t r = 0; r < rows; ++r) {
        for (std::size_t c = 0; c < width; ++c) data[r * width + c] = static_cast<float>(at(r, c));
      }
      return a;
    };
    o["uav_xyz"] = floats(m, 3, [&](std::size_t j, std::size_t c) { return s.uavs[j].xyz[static_cast<int>(c)]; });
    o["uav_next_waypoint"] =
        floats(m, 3, [&](std::size_t j, std::size_t c) { return s.uavs[j].next_waypoint_xyz[static_cast<int>(c)]; });
    o["uav_energy_j"] = floats(m, 0, [&](std::size_t j, std::size_t) { return s.uavs[j].energy_j; });
    o["uav_soc"] = floats(m, 0, [&](std::size_t j, std::size_t) { return s.uavs[j].energy_j / s.uavs[j].capacity_j; });
    o["uav_buffer_frames"] = floats(m, 0, [&](std::size_t j, std::size_t) { return s.uavs[j].buffer_frames; });
    o["uav_alive"] = Column<std::int8_t>(m, [&](std::size_t j) { return static_cast<std::int8_t>(s.uavs[j].alive); });
    o["tower_xyz"] = floats(n, 3, [&](std::size_t i, std::size_t c) { return s.towers[i].panel_xyz[static_cast<int>(c)]; });
    o["tower_frames"] = floats(n, 0, [&](std::size_t i, std::size_t) { return s.towers[i].data_frames; });
    // Every panel is free at a decision: the epoch's trips start from it.
    o["tower_free_panels"] = Column<std::int32_t>(n, [&](std::size_t i) { return s.towers[i].panels; });
    py::array_t<std::int8_t> mask({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(n)});
    std::int8_t* bits = mask.mutable_data();
    for (std::size_t j = 0; j < m; ++j) {
      for (std::size_t i = 0; i < n; ++i) bits[j * n + i] = core_->Feasible(static_cast<int>(j), static_cast<int>(i));
    }
    o["mask"] = mask;
    o["epoch"] = Column<std::int32_t>(1, [&](std::size_t) { return core_->epoch(); });
    return o;
  }

  static py::dict OutcomeDict(const EpochOutcome& out) {
    py::dict d;
    d["reward"] = out.reward;
    d["r_data"] = out.r_data;
    d["r_power"] = out.r_power;
    py::list matching;
    for (const scheduler::Assignment& a : out.matching) {
      py::dict pair;
      pair["uav"] = a.uav;
      pair["tower"] = a.tower;
      matching.append(pair);
    }
    d["matching"] = matching;
    d["dropped"] = out.dropped;
    return d;
  }

  py::dict Step(const std::vector<int>& action) {
    EpochOutcome out;
    {
      py::gil_scoped_release release;
      out = core_->Step(action);
    }
    return OutcomeDict(out);
  }

  py::object State() const { return FromJson(scheduler::StateToJson(core_->state(), -1)); }
  bool terminated() const { return core_->terminated(); }
  int epoch() const { return core_->epoch(); }
  int epochs() const { return core_->epochs(); }
  int uavs() const { return static_cast<int>(core_->state().uavs.size()); }
  int towers() const { return static_cast<int>(core_->state().towers.size()); }
  std::int64_t default_seed() const { return default_seed_; }
  bool fast() const { return core_->fast(); }
  SchedulingCore& core() { return *core_; }

 private:
  std::unique_ptr<SchedulingCore> core_;
  double epsilon_ = scheduler::kReportEpsilon;
  scheduler::RewardKind reward_ = scheduler::RewardKind::kNormalized;
  std::int64_t default_seed_ = 1;
};

/// Steps every core with its row of `actions` (StepAll), the GIL released.
py::list StepEnvCores(const std::vector<EnvCore*>& cores, const std::vector<std::vector<int>>& actions, int threads) {
  if (actions.size() != cores.size()) {
    throw py::value_error("actions: " + std::to_string(actions.size()) + " rows; expected one per environment, " +
                          std::to_string(cores.size()));
  }
  std::vector<SchedulingCore*> plain;
  for (EnvCore* c : cores) plain.push_back(&c->core());
  std::vector<EpochOutcome> outcomes;
  {
    py::gil_scoped_release release;
    outcomes = StepAll(plain, actions, threads);
  }
  py::list out;
  for (const EpochOutcome& o : outcomes) out.append(EnvCore::OutcomeDict(o));
  return out;
}

/// `uavsim schedule`'s decision for `state` (a dict of the state format).
py::object Decide(const py::object& state, const std::string& policy, std::optional<double> epsilon,
                  const std::string& reward, std::uint64_t seed, double time_budget_s) {
  if (epsilon && !(*epsilon >= 0.0 && *epsilon <= 1.0)) {
    throw py::value_error("epsilon = " + std::to_string(*epsilon) + "; allowed: [0, 1]");
  }
  std::unique_ptr<scheduler::Policy> p;
  scheduler::State s;
  try {
    p = scheduler::MakePolicy(policy, epsilon.value_or(scheduler::kPolicyDefaultEpsilon),
                              scheduler::RewardFromName(reward), seed, time_budget_s);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("policy ") + policy + ": " + e.what());
  }
  try {
    s = scheduler::StateFromJson(ToJson(state));
  } catch (const scheduler::StateError& e) {
    throw py::value_error(std::string("state: ") + e.what());
  }
  scheduler::Decision decision;
  double wall_s = 0.0;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    decision = p->Decide(s);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return FromJson(scheduler::DecisionToJson(decision, wall_s));
}

}  // namespace
}  // namespace uavsim::python

PYBIND11_MODULE(_uavsim, m) {
  using uavsim::python::Simulation;
  m.doc() = "uavsim: the simulator of infrastructure-assisted multi-UAV surveillance networks (docs/python.md)";
  py::class_<Simulation>(m, "Simulation",
                         "One simulation of a scenario: a built-in name (paper, city) or a TOML file, "
                         "its keys changed by `overrides` as `--set` changes them")
      .def(py::init<const std::string&, const py::dict&, std::optional<std::int64_t>, const py::object&, int>(),
           py::arg("scenario") = "paper", py::arg("overrides") = py::dict(), py::arg("seed") = py::none(),
           py::arg("policy") = py::none(), py::arg("threads") = 0)
      .def("step", &Simulation::Step, py::arg("n") = 1, "Advances n physics ticks")
      .def("run_until", &Simulation::RunUntil, py::arg("t_s"), "Steps until the clock reaches t_s")
      .def("run_epoch", &Simulation::RunEpoch, "Steps to the end of the epoch under way")
      .def_property_readonly("time_s", &Simulation::time_s)
      .def_property_readonly("epoch", &Simulation::epoch, "The epoch under way, from 0")
      .def_property_readonly("done", &Simulation::done, "Whether every epoch of the plan is flown")
      .def("uavs", &Simulation::Uavs, "The fleet now: a dict of numpy arrays, one row a UAV")
      .def("towers", &Simulation::Towers, "The towers now: a dict of numpy arrays, one row a tower")
      .def("state", &Simulation::State, "The scheduler's state for the epoch under way (docs/scheduler.md)")
      .def("summary", &Simulation::Summary, "summary.json of the run so far")
      .def("render", &Simulation::Render, py::arg("uav"), py::arg("width") = py::none(), py::arg("height") = py::none(),
           py::arg("outputs") = std::vector<std::string>{"rgb"}, py::arg("camera") = py::none(),
           "UAV uav's camera now, as the run's dataset draws it: (H, W, 3) uint8 rgb, (H, W) float32 depth [m], "
           "(H, W) uint8 segmentation; one output its array, several a dict")
      .def("write", &Simulation::Write, py::arg("out_dir"), py::arg("dump_states") = false,
           "Writes the run folder of the run so far, as `uavsim run` writes it");
  using uavsim::python::EnvCore;
  py::class_<EnvCore>(m, "_EnvCore", "The scheduling environment's engine (uavsim.env wraps it)")
      .def(py::init<const std::string&, const py::dict&, bool, std::optional<double>, const std::string&>(),
           py::arg("scenario"), py::arg("overrides"), py::arg("fast"), py::arg("epsilon"), py::arg("reward"))
      .def("reset", &EnvCore::Reset, py::arg("seed"))
      .def("observe", &EnvCore::Observe)
      .def("step", &EnvCore::Step, py::arg("action"))
      .def("state", &EnvCore::State)
      .def_property_readonly("terminated", &EnvCore::terminated)
      .def_property_readonly("epoch", &EnvCore::epoch, "Epochs flown in this episode")
      .def_property_readonly("epochs", &EnvCore::epochs)
      .def_property_readonly("uavs", &EnvCore::uavs)
      .def_property_readonly("towers", &EnvCore::towers)
      .def_property_readonly("default_seed", &EnvCore::default_seed)
      .def_property_readonly("fast", &EnvCore::fast);
  m.def("_step_env_cores", &uavsim::python::StepEnvCores, py::arg("cores"), py::arg("actions"), py::arg("threads"));
  m.def("decide", &uavsim::python::Decide, py::arg("state"), py::arg("policy") = "proposed",
        py::arg("epsilon") = py::none(), py::arg("reward") = "normalized", py::arg("seed") = 1,
        py::arg("time_budget_s") = 1.0, "One decision for a state, as `uavsim schedule` prints it");
}
