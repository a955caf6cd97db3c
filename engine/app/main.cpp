// uavsim: the command-line program. Thin by design: it parses, validates, calls the library and
// reports. Bad input exits with status 2 and a message that says what was wrong and what is allowed.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenario_command.h"
#include "uavsim/bench/physics_bench.h"
#include "uavsim/bench/render_bench.h"
#include "uavsim/bench/scheduler_bench.h"
#include "uavsim/bench/train_bench.h"
#include "uavsim/engine/dataset_run.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/atomic_file.h"
#include "uavsim/engine/compare.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/learning/training_run.h"
#include "uavsim/render/video_writer.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/state_json.h"
#include "uavsim/vehicles/rotor_power_model.h"

namespace {

/// "a,b,c"
std::string CommaList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  return list;
}

/// "a, b, c": `names` in order, the first marked "(default)", with `before` ahead of them.
std::string NameList(const std::string& before, const std::vector<std::string>& names) {
  std::string list = before;
  for (std::size_t k = 0; k < names.size(); ++k) {
    list += (list.empty() ? "" : ", ") + names[k] + (k == 0 ? " (default)" : "");
  }
  return list;
}

namespace engine = uavsim::engine;
namespace vehicles = uavsim::vehicles;
namespace scheduler = uavsim::scheduler;

constexpr int kBadInput = 2;

/// Input the user can fix; reported as "uavsim: <message>" with exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

engine::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& sets,
                              std::optional<std::int64_t> seed,
                              const std::vector<engine::ScenarioOverride>& flags = {}) {
  std::vector<engine::ScenarioOverride> overrides;
  for (const std::string& s : sets) overrides.push_back(engine::ParseOverride(s));
  overrides.insert(overrides.end(), flags.begin(), flags.end());
  if (seed) overrides.push_back({"scenario.seed", std::to_string(*seed), "--seed " + std::to_string(*seed)});
  return engine::LoadScenarioArgument(path, overrides);
}

/// A one-line progress display, redrawn at most four times a second, on a terminal only.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled, double duration_s) : enabled_(enabled && isatty(STDERR_FILENO)), duration_(duration_s) {}
  void Update(const engine::Simulation& sim) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    int charging = 0;
    for (const engine::UavState& u : sim.uavs()) {
      charging += u.trip.phase != engine::TripPhase::kNone;
    }
    const double decide_ms = sim.decisions().empty() ? 0.0 : 1e3 * sim.decisions().back().wall_s;
    std::fprintf(stderr,
                 "\r  t = %5.0f / %.0f s  (%3.0f %%)  %4.0fx real time  %d/%zu UAVs alive, %d on charging trips, "
                 "last decision %.0f ms ",
                 sim.time_s(), duration_, 100.0 * sim.time_s() / duration_, sim.time_s() / wall,
                 sim.uavs_alive(), sim.uavs().size(), charging, decide_ms);
    drawn_ = true;
  }
  ~ProgressLine() {
    if (drawn_) std::fprintf(stderr, "\r%120s\r", "");
  }

 private:
  bool enabled_;
  double duration_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

/// A scenario argument: a file, or a built-in scenario's name.
CLI::Validator ScenarioFileOrName() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto names = engine::BuiltinScenarioNames();
        if (std::filesystem::is_regular_file(text) || std::find(names.begin(), names.end(), text) != names.end()) {
          return {};
        }
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        return "'" + text + "' is neither a scenario file nor a built-in scenario (" + list + ")";
      },
      "FILE or " + [] {
        std::string list;
        for (const std::string& n : engine::BuiltinScenarioNames()) list += (list.empty() ? "" : "|") + n;
        return list;
      }());
}

/// A validator for a strictly positive number, with a message that says so.
CLI::Validator Positive(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) {
          return "'" + text + "' is not allowed; expected " + what + " > 0";
        }
        return {};
      },
      "> 0");
}

/// The --seed value: empty for "the scenario's", else an integer in [0, 2^63 - 1].
std::optional<std::int64_t> ParseSeed(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::int64_t seed = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (error != std::errc() || end != text.data() + text.size() || seed < 0) {
    throw UsageError("--seed " + text + ": expected an integer in [0, " +
                     std::to_string(std::numeric_limits<std::int64_t>::max()) + "]");
  }
  return seed;
}

struct RunArgs {
  std::string scenario;
  std::string policy;
  std::string epsilon;
  std::string reward;
  bool dump_states = false;
  bool video = false;
  std::optional<int> onboard_video;  ///< UAV id
  std::string seed_text;
  std::string out;
  double duration_s = 0.0;
  std::vector<std::string> sets;
  bool quiet = false;
  bool no_render = false;
  bool no_report = false;
  int test_frames = 300;
  std::string dataset_format = "imagefolder";
};

/// The formats of a --dataset-format list.
std::vector<uavsim::render::DatasetFormat> DatasetFormats(const std::string& list) {
  try {
    return uavsim::render::ParseDatasetFormats(list);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--dataset-format " + list + ": " + e.what());
  }
}

/// Renders a run's dataset and reports it (unless quiet).
void RenderDataset(const std::filesystem::path& run_dir, const engine::DatasetOptions& options, bool quiet) {
  if (!quiet) std::fprintf(stderr, "rendering the dataset of %s ...\n", run_dir.c_str());
  const uavsim::render::DatasetSummary d = engine::RenderRunDataset(run_dir, options);
  if (quiet) return;
  const std::filesystem::path out = (options.out_dir.empty() ? run_dir : options.out_dir) / "dataset";
  std::printf("dataset written to %s: %d frames (default %d, smoke %d, fire %d) and %d held-out test frames "
              "in %.1f s (%.0f frames/s)\n",
              out.c_str(), d.frames, d.per_class[0], d.per_class[1], d.per_class[2], d.test_frames, d.render_s,
              (d.frames + d.test_frames) / std::max(d.render_s, 1e-9));
}

int Run(const RunArgs& a) {
  // --policy, --epsilon and --reward are the scenario's [scheduler] keys, checked the same way.
  std::vector<engine::ScenarioOverride> flags;
  if (!a.policy.empty()) flags.push_back({"scheduler.policy", a.policy, "--policy " + a.policy});
  if (!a.epsilon.empty()) flags.push_back({"scheduler.epsilon", a.epsilon, "--epsilon " + a.epsilon});
  if (!a.reward.empty()) flags.push_back({"scheduler.reward", a.reward, "--reward " + a.reward});
  const engine::Scenario scenario = LoadScenario(a.scenario, a.sets, ParseSeed(a.seed_text), flags);
  engine::DatasetOptions dataset;
  dataset.test_frames_per_class = a.test_frames;
  dataset.formats = DatasetFormats(a.dataset_format);
  engine::RunOptions options;
  options.duration_s = a.duration_s;
  options.dump_states = a.dump_states;
  options.video = a.video;
  options.onboard_video_uav = a.onboard_video;
  try {
    engine::CheckRunOptions(scenario, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--onboard-video " + std::to_string(*a.onboard_video) + ": " + e.what());
  }
  if (a.video || a.onboard_video) uavsim::render::VideoWriter::QuietLibraryLogs();
  options.out_dir = a.out.empty() ? std::filesystem::path("runs") / (scenario.name + "-" + scenario.scheduling.policy +
                                                                     "-seed" + std::to_string(scenario.seed))
                                  : std::filesystem::path(a.out);
  const double duration = a.duration_s > 0.0 ? a.duration_s : scenario.plan.duration_s();
  engine::RunResult result;
  {
    ProgressLine progress(!a.quiet, duration);
    result = engine::RunToFolder(scenario, options, [&progress](const engine::Simulation& sim) { progress.Update(sim); });
  }
  if (!a.quiet) {
    std::printf("run written to %s: %.0f s simulated in %.2f s (%.0fx real time), %d/%d UAVs alive\n",
                options.out_dir.c_str(), result.sim_time_s, result.wall_time_s,
                result.sim_time_s / result.wall_time_s, result.uavs_alive, scenario.uav_count());
  }
  if (!a.no_render) RenderDataset(options.out_dir, dataset, a.quiet);
  if (!a.no_report) engine::WriteRunReport(options.out_dir);
  if (a.quiet) return 0;
  // Where to look, last, so that it is what a terminal shows when the run ends.
  const auto show = [&](const char* what, const std::filesystem::path& path) {
    if (std::filesystem::exists(path)) std::printf("  %-8s %s\n", what, path.c_str());
  };
  std::printf("run folder %s\n", options.out_dir.c_str());
  show("report", options.out_dir / "report.html");
  show("dataset", options.out_dir / "dataset");
  show("video", options.out_dir / "video.mp4");
  if (a.onboard_video) show("onboard", options.out_dir / ("onboard_" + std::to_string(*a.onboard_video) + ".mp4"));
  return 0;
}

struct ScheduleArgs {
  std::string state_file;
  std::string policy = scheduler::PolicyNames().front();
  std::string epsilon;
  std::string reward = scheduler::RewardNames().front();
  std::uint64_t seed = 1;
  std::string time_budget = "1";
};

/// `uavsim schedule`: one decision for a state file, as JSON on stdout, with the wall time the
/// decision took (docs/scheduler.md section 11).
int Schedule(const ScheduleArgs& a) {
  std::ifstream in(a.state_file, std::ios::binary);
  if (!in) throw UsageError(a.state_file + ": cannot open the state file");
  std::ostringstream text;
  text << in.rdbuf();
  double epsilon = scheduler::kPolicyDefaultEpsilon;
  if (!a.epsilon.empty()) {
    char* end = nullptr;
    epsilon = std::strtod(a.epsilon.c_str(), &end);
    if (end == a.epsilon.c_str() || *end != '\0' || !(epsilon >= 0.0 && epsilon <= 1.0)) {
      throw UsageError("--epsilon " + a.epsilon + ": expected a number in [0, 1]");
    }
  }
  scheduler::RewardKind kind;
  try {
    kind = scheduler::RewardFromName(a.reward);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--" + std::string(e.what()));
  }
  char* budget_end = nullptr;
  const double time_budget_s = std::strtod(a.time_budget.c_str(), &budget_end);
  if (budget_end == a.time_budget.c_str() || *budget_end != '\0' || !(time_budget_s > 0.0) ||
      !std::isfinite(time_budget_s)) {
    throw UsageError("--time-budget " + a.time_budget + ": expected a number of seconds > 0");
  }
  std::unique_ptr<scheduler::Policy> policy;
  try {
    policy = scheduler::MakePolicy(a.policy, epsilon, kind, a.seed, time_budget_s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--policy ") + a.policy + ": " + e.what());
  }
  scheduler::State state;
  try {
    state = scheduler::StateFromJson(text.str());
  } catch (const scheduler::StateError& e) {
    throw UsageError(a.state_file + ": " + e.what());
  }
  const auto start = std::chrono::steady_clock::now();
  const scheduler::Decision decision = policy->Decide(state);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s\n", scheduler::DecisionToJson(decision, wall_s).c_str());
  return 0;
}

struct TrainArgs {
  std::string run_dir;
  uavsim::learning::TrainingOptions options;
  int input_size = 0;  // 0: the model's default
  bool no_augment = false;
  std::string curve;
  std::vector<std::string> pools;
  bool quiet = false;
};

/// A progress bar redrawn after every batch, on a terminal only.
class TrainingBar {
 public:
  explicit TrainingBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void Update(const std::string& what, int epoch, int epochs, std::int64_t done, std::int64_t total,
              const uavsim::learning::EpochStats& running) {
    if (!enabled_) return;
    constexpr int kCells = 24;
    const int filled = static_cast<int>(kCells * done / std::max<std::int64_t>(total, 1));
    std::fprintf(stderr, "\r  %s  epoch %2d/%d [%s%s] %4lld/%lld  loss %.3f  accuracy %5.1f %% ", what.c_str(),
                 epoch + 1, epochs, std::string(filled, '#').c_str(), std::string(kCells - filled, '.').c_str(),
                 static_cast<long long>(done), static_cast<long long>(total), running.loss, 100.0 * running.accuracy);
    drawn_ = true;
  }
  /// Clears the bar, so that what is printed next starts on a clean line.
  void Clear() {
    if (drawn_) std::fprintf(stderr, "\r%100s\r", "");
    drawn_ = false;
  }
  ~TrainingBar() { Clear(); }

 private:
  bool enabled_;
  bool drawn_ = false;
};

/// Comma-separated positive integers, e.g. "50,100,200".
std::vector<int> ParseSizes(const std::string& text) {
  std::vector<int> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    int n = 0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), n);
    if (error != std::errc() || end != item.data() + item.size() || n < 1) {
      throw UsageError("--curve " + text + ": expected frame counts > 0 separated by commas, e.g. 50,100,200");
    }
    sizes.push_back(n);
  }
  if (sizes.empty()) throw UsageError("--curve: expected at least one frame count");
  return sizes;
}

/// `uavsim train`: every tower's classifier, training.json and the paper's table; or, with
/// --curve, the learning curve into learning_curve.json.
int Train(TrainArgs a) {
  namespace learning = uavsim::learning;
  const std::vector<std::string> models = learning::ModelNames();
  if (std::find(models.begin(), models.end(), a.options.model) == models.end()) {
    std::string allowed;
    for (const std::string& m : models) allowed += (allowed.empty() ? "" : ", ") + m;
    throw UsageError("--model " + a.options.model + ": allowed: " + allowed);
  }
  a.options.input_size = a.input_size > 0 ? a.input_size : learning::DefaultInputSize(a.options.model);
  a.options.augment = !a.no_augment;
  if (a.options.threads == 0) a.options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::filesystem::path run_dir(a.run_dir);
  TrainingBar bar(!a.quiet);
  try {
    if (!a.curve.empty()) {
      const std::vector<int> sizes = ParseSizes(a.curve);
      std::vector<std::filesystem::path> pools(a.pools.begin(), a.pools.end());
      int test_frames = 0;
      const auto points = learning::RunLearningCurve(
          run_dir, pools, sizes, a.options, &test_frames,
          [&](int epoch, std::int64_t done, std::int64_t total, const learning::EpochStats& running) {
            bar.Update(std::to_string(total) + " frames", epoch, a.options.epochs, done, total, running);
          });
      engine::WriteTextAtomically(run_dir / "learning_curve.json", learning::LearningCurveJson(points, a.options, test_frames));
      engine::WriteRunReport(run_dir);
      bar.Clear();
      if (a.quiet) return 0;
      std::printf("learning curve (%s, %d epochs, test set %d frames), written to %s\n", a.options.model.c_str(),
                  a.options.epochs, test_frames, (run_dir / "learning_curve.json").c_str());
      std::printf("  frames  test accuracy  test loss\n");
      for (const auto& p : points) std::printf("  %6d  %11.1f %%  %9.3f\n", p.frames, 100.0 * p.test_accuracy, p.test_loss);
      return 0;
    }
    const learning::TrainingReport report = learning::TrainRunFolder(
        run_dir, a.options,
        [&](int tower, int towers, int epoch, std::int64_t done, std::int64_t total, const learning::EpochStats& running) {
          bar.Update("tower " + std::to_string(tower + 1) + "/" + std::to_string(towers), epoch, a.options.epochs, done,
                     total, running);
        });
    engine::WriteTextAtomically(run_dir / "training.json", learning::TrainingJson(report));
    engine::WriteRunReport(run_dir);  // now with the training
    bar.Clear();
    if (a.quiet) return 0;
    std::printf("%s", learning::TrainingTable(report).c_str());
    std::printf("written to %s in %.1f s; report: %s\n", (run_dir / "training.json").c_str(), report.wall_s,
                (run_dir / "report.html").c_str());
  } catch (const learning::RunFolderError& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return 0;
}

struct CompareArgs {
  std::string scenario;
  std::string policies = CommaList(scheduler::PaperPolicyNames());
  int seeds = 1;
  bool no_train = false;
  std::string out;
  double duration_s = 0.0;
  std::vector<std::string> sets;
  std::string model = "cnn";
  int epochs = 20;
  int threads = 0;
  int test_frames = 300;
  bool quiet = false;
};

/// `uavsim compare`: the policies over the same seeds, trained, into one report.
int Compare(const CompareArgs& a) {
  engine::CompareRequest request;
  request.scenario_file = a.scenario;
  for (const std::string& s : a.sets) request.overrides.push_back(engine::ParseOverride(s));
  request.policies.clear();
  std::stringstream list(a.policies);
  for (std::string p; std::getline(list, p, ',');) {
    if (p.empty()) throw UsageError("--policies " + a.policies + ": expected names separated by commas");
    request.policies.push_back(p);
  }
  if (request.policies.empty()) throw UsageError("--policies: expected at least one policy");
  request.seeds = a.seeds;
  request.duration_s = a.duration_s;
  request.train = !a.no_train;
  request.training.model = a.model;
  request.training.epochs = a.epochs;
  request.training.input_size = uavsim::learning::DefaultInputSize(a.model);
  request.training.threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  request.test_frames_per_class = a.test_frames;
  const engine::Scenario first = LoadScenario(a.scenario, a.sets, std::nullopt);
  request.out_dir = a.out.empty() ? std::filesystem::path("runs") / ("compare-" + first.name) : std::filesystem::path(a.out);
  const double duration = a.duration_s > 0.0 ? a.duration_s : first.plan.duration_s();

  std::optional<ProgressLine> line;
  TrainingBar bar(!a.quiet);
  engine::CompareProgress progress;
  progress.stage = [&](const std::string& stage) {
    line.reset();
    bar.Clear();
    if (!a.quiet) std::fprintf(stderr, "%s\n", stage.c_str());
    line.emplace(!a.quiet, duration);
  };
  progress.run = [&](const engine::Simulation& sim) { line->Update(sim); };
  progress.training = [&](int tower, int towers, int epoch, std::int64_t done, std::int64_t total,
                          const uavsim::learning::EpochStats& running) {
    bar.Update("tower " + std::to_string(tower + 1) + "/" + std::to_string(towers), epoch, a.epochs, done, total, running);
  };
  if (!a.no_train && a.model != "cnn" && !a.quiet) {
    std::fprintf(stderr, "note: %s on a CPU takes long; cnn is the CPU default\n", a.model.c_str());
  }
  const engine::CompareResult result = engine::RunComparison(request, progress);
  line.reset();
  bar.Clear();
  if (!a.quiet) {
    std::printf("compared %zu policies over %d seed(s) (%d runs) in %.0f s; report: %s\n", request.policies.size(),
                request.seeds, result.runs, result.wall_s, result.report.c_str());
  }
  return 0;
}

struct SpeedRange {
  double from = 0.0, to = 30.0, step = 1.0;
};

SpeedRange ParseSpeeds(const std::string& text) {
  SpeedRange r;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &r.from, &r.to, &r.step, &extra) != 3 || !(r.from >= 0.0) ||
      !(r.to >= r.from) || !(r.step > 0.0) || (r.to - r.from) / r.step > 1e6) {
    throw UsageError("--speeds " + text + ": expected A:B:STEP with 0 <= A <= B, STEP > 0 and at most 1e6 rows (m/s)");
  }
  return r;
}

int Power(const std::string& preset, const std::string& speeds, const std::vector<std::string>& sets) {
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
  return 0;
}

int BenchPhysics(bool json, int uavs, std::optional<double> seconds_given, std::optional<int> repeats_given) {
  const double seconds = seconds_given.value_or(uavsim::bench::DefaultPhysicsBenchSeconds(uavs));
  const int repeats = repeats_given.value_or(uavsim::bench::DefaultPhysicsBenchRepeats(uavs));
  if (!json) {
    std::fprintf(stderr, "bench physics: %d UAVs, %d x (uavsim run --no-render --no-report, raw Bullet) over %.0f s simulated...\n",
                 uavs, repeats, seconds);
  }
  const uavsim::bench::PhysicsBenchResult r = uavsim::bench::RunPhysicsBench(uavs, seconds, repeats);
  if (json) {
    std::printf("{\"sim_rtf\": %.2f, \"raw_bullet_rtf\": %.2f, \"ratio\": %.4f, \"uavs\": %d, \"simulated_s\": %.1f, \"decisions\": %d, "
                "\"charging_sessions\": %d, \"contents_delivered\": %d}\n",
                r.sim_rtf, r.raw_bullet_rtf, r.ratio, r.uavs, r.simulated_s, r.decisions, r.charging_sessions, r.contents_delivered);
  } else {
    if (r.uavs == uavsim::bench::kPaperBenchUavs) {
      std::printf("physics benchmark: the paper scenario as uavsim run --no-render --no-report runs it, policy proposed, "
                  "10 UAVs, 240 Hz physics, 48 Hz control, %.0f s simulated (%ld steps), median of %d\n",
                  r.simulated_s, r.steps, r.repeats);
    } else {
      std::printf("physics benchmark: a generated city-like scenario (random trajectories, %d towers on a grid with %d panels, "
                  "%.2f km map) as uavsim run --no-render --no-report runs it, policy proposed, %d UAVs, 240 Hz physics, "
                  "48 Hz control, %.0f s simulated (%ld steps), median of %d\n",
                  r.towers, r.panels, r.map_size_m / 1000.0, r.uavs, r.simulated_s, r.steps, r.repeats);
    }
    std::printf("  simulator   %8.1fx real time (%d decisions, %d landings to charge, %d contents delivered, "
                "records written)\n", r.sim_rtf, r.decisions, r.charging_sessions, r.contents_delivered);
    std::printf("  raw Bullet  %8.1fx real time (%d bare bodies, applied forces)\n", r.raw_bullet_rtf, r.uavs);
    std::printf("  ratio       %8.3f\n", r.ratio);
  }
  return 0;
}

int BenchScheduler(bool json, int repeats) {
  if (!json) std::fprintf(stderr, "bench scheduler: %d seeded instances per figure...\n", repeats);
  const uavsim::bench::SchedulerBenchResult r = uavsim::bench::RunSchedulerBench(repeats);
  if (json) {
    std::printf("{\"exact_10x5_ms\": %.4f, \"bruteforce_10x5_ms\": %.3f, \"exact_20x10_ms\": %.3f, "
                "\"large_1000x100_ms\": %.3f, \"large_gap\": %.6f, \"lookahead_10x5_ms\": %.3f, "
                "\"exact_10x5_paper_ms\": %.4f, \"bruteforce_precomputed_10x5_ms\": %.3f, \"large_gap_mean\": %.6f, "
                "\"proposed_1000x100_ms\": %.3f, \"proposed_1000x100_gap\": %.6f, \"proposed_1000x100_gap_worst\": %.6f, "
                "\"instances\": %d, \"warmup_calls\": %d, \"timed_samples\": %d}\n",
                r.exact_10x5_ms, r.bruteforce_10x5_ms, r.exact_20x10_ms, r.large_1000x100_ms, r.large_gap,
                r.lookahead_10x5_ms, r.exact_10x5_paper_ms, r.bruteforce_precomputed_10x5_ms, r.large_gap_mean,
                r.proposed_1000x100_ms, r.proposed_1000x100_gap, r.proposed_1000x100_gap_worst,
                r.repeats, r.warmup_calls, r.timed_samples);
    return 0;
  }
  std::printf("scheduler benchmark: per instance %d warm-up calls, then the median of %d timed samples; the median "
              "over %d seeded paper-like instances\n", r.warmup_calls, r.timed_samples, r.repeats);
  std::printf("  exact 10 x 5            %10.4f ms   (paper reward %.4f ms)\n", r.exact_10x5_ms, r.exact_10x5_paper_ms);
  std::printf("  brute force 10 x 5      %10.3f ms   (%.0fx the exact solver; 63,591 matchings, per-pair energies "
              "precomputed)\n", r.bruteforce_precomputed_10x5_ms, r.bruteforce_precomputed_10x5_ms / r.exact_10x5_ms);
  std::printf("  SolveBruteForce 10 x 5  %10.3f ms   (the tests' reference: Predict and Reward for every matching)\n",
              r.bruteforce_10x5_ms);
  std::printf("  exact 20 x 10           %10.3f ms\n", r.exact_20x10_ms);
  std::printf("  large fleet 1000 x 100  %10.3f ms\n", r.large_1000x100_ms);
  std::printf("  large-fleet gap         %10.4f %% worst, %.4f %% mean (%s)\n", 100.0 * r.large_gap,
              100.0 * r.large_gap_mean, r.large_gap_instances.c_str());
  std::printf("  lookahead 10 x 5        %10.3f ms\n", r.lookahead_10x5_ms);
  std::printf("  proposed 1000 x 100     %10.3f ms   (1 s budget; proven gap %.2f %% median, %.2f %% worst)\n",
              r.proposed_1000x100_ms, 100.0 * r.proposed_1000x100_gap, 100.0 * r.proposed_1000x100_gap_worst);
  return 0;
}

int BenchTrain(bool json, const uavsim::bench::TrainBenchOptions& options) {
  if (!json) std::fprintf(stderr, "bench train: %d x (uavsim's loop, bare libtorch) over %d samples...\n", options.repeats, options.samples);
  const uavsim::bench::TrainBenchResult r = uavsim::bench::RunTrainBench(options);
  if (json) {
    std::printf("{\"model\": \"%s\", \"input_size\": %d, \"threads\": %d, \"samples_per_s\": %.1f, "
                "\"bare_samples_per_s\": %.1f, \"ratio\": %.4f}\n",
                r.model.c_str(), r.input_size, r.threads, r.samples_per_s, r.bare_samples_per_s, r.ratio);
    return 0;
  }
  std::printf("training benchmark: %s at %d x %d, Adam, batch 77, %d thread(s), %d samples a run, median of %d\n",
              r.model.c_str(), r.input_size, r.input_size, r.threads, r.samples, r.repeats);
  std::printf("  uavsim        %8.1f samples/s  (shuffled batches, flips and turns, loss and accuracy)\n", r.samples_per_s);
  std::printf("  bare libtorch %8.1f samples/s  (the same network on one fixed batch)\n", r.bare_samples_per_s);
  std::printf("  ratio         %8.3f\n", r.ratio);
  return 0;
}

int BenchRender(bool json, const uavsim::bench::RenderBenchOptions& options) {
  if (!json) {
    std::fprintf(stderr, "bench render: %d x (renderer over %d frames, raw OSMesa, the dataset of a %.0f s run, %.0f s "
                 "flown with and without cameras, %d-frame video)...\n", options.repeats, options.frames,
                 options.dataset_seconds, options.vision_seconds, options.video_frames);
  }
  uavsim::render::VideoWriter::QuietLibraryLogs();  // x264 would print its statistics per video
  const uavsim::bench::RenderBenchResult r = uavsim::bench::RunRenderBench(options);
  if (json) {
    std::printf(
        "{\"dataset_fps_224\": %.1f, \"raw_osmesa_fps\": %.1f, \"ratio\": %.4f, "
        "\"vision_rtf\": %.2f, \"vision_physics_rtf\": %.2f, \"vision_ratio\": %.4f, "
        "\"video_fps\": %.2f, \"render_fps_224\": %.1f, \"dataset_ratio\": %.4f, "
        "\"dataset_frames\": %d, \"dataset_test_frames\": %d, \"dataset_test_renders\": %d}\n",
        r.dataset_fps_224, r.raw_osmesa_fps, r.ratio, r.vision_rtf, r.vision_physics_rtf,
        r.vision_ratio, r.video_fps, r.render_fps_224, r.dataset_ratio, r.dataset_frames,
        r.dataset_test_frames, r.dataset_test_renders);
    return 0;
  }
  std::printf("render benchmark on the paper scene, median of %d\n", r.repeats);
  std::printf("(a) nadir 224 x 224 frames (RGB + segmentation)\n");
  std::printf("  renderer     %8.1f frames/s  (%d frames drawn alone, %.0f triangles, %.0f draw calls a frame)\n",
              r.render_fps_224, r.frames, r.triangles_per_frame, r.draw_calls_per_frame);
  std::printf("  raw OSMesa   %8.1f frames/s  (the same triangles, one shader, one draw, the same read-back)\n",
              r.raw_osmesa_fps);
  std::printf("  ratio        %8.3f\n", r.ratio);
  std::printf("  dataset      %8.1f frames/s  (the dataset of a %.0f s run: %d content and %d test frames, %d test "
              "renders,\n               labelled, PNG, manifest, set-up included; %.3f of the renderer alone)\n",
              r.dataset_fps_224, r.dataset_seconds, r.dataset_frames, r.dataset_test_frames, r.dataset_test_renders,
              r.dataset_ratio);
  std::printf("(b) gym-pybullet-drones' vision conditions: 10 UAVs, 240 Hz physics, 48 Hz control, policy none, "
              "%.0f s simulated;\n    every UAV's camera 64 x 48 RGB + depth + segmentation at 24 frames/s "
              "(%ld frames)\n", r.vision_seconds, r.vision_frames);
  std::printf("  with cameras %8.2fx real time  (gym-pybullet-drones publishes 0.2x for 5 drones)\n", r.vision_rtf);
  std::printf("  physics only %8.2fx real time  (the same simulation, no cameras)\n", r.vision_physics_rtf);
  std::printf("  ratio        %8.3f\n", r.vision_ratio);
  std::printf("(c) uavsim run --video: %d frames of the overview camera at 1280 x 720 with the HUD, H.264, set-up "
              "included\n", r.video_frames);
  std::printf("  video        %8.2f frames/s  (rendered, painted and encoded)\n", r.video_fps);
  std::printf("on %s\n", r.renderer.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uavsim: physics-backed simulator of infrastructure-assisted multi-UAV surveillance networks"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");

  RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate one run of a scenario (default: the paper's) into a run folder");
  run_cmd->add_option("scenario", run.scenario,
                      "Scenario TOML laid over the paper's, or a built-in scenario: paper (the default), city "
                      "(1,000 UAVs, 100 towers)")
      ->check(ScenarioFileOrName());
  run_cmd->add_option("--policy", run.policy,
                      "Scheduling policy: " + NameList("none (no charging)", scheduler::PolicyNames()));
  run_cmd->add_option("--epsilon", run.epsilon, "Weight on R_data in [0, 1] (default: the policy's own)");
  run_cmd->add_option("--reward", run.reward, "Reward the policy optimizes: " + NameList("", scheduler::RewardNames()));
  run_cmd->add_flag("--video", run.video,
                    "Write video.mp4: H.264 1280 x 720, 30 frames/s, 60x time, overview camera, UAV markers and HUD");
  run_cmd->add_option("--onboard-video", run.onboard_video,
                      "Write onboard_<UAV>.mp4 from UAV <UAV>'s own camera (the uav id of telemetry.csv): "
                      "H.264 640 x 480, 30 frames/s, 60x time");
  run_cmd->add_flag("--dump-states", run.dump_states, "Write the scheduler's input of every epoch to states/epoch_<k>.json");
  run_cmd->add_option("--seed", run.seed_text, "Seed of every random draw, 0 to 2^63 - 1 (overrides scenario.seed)");
  run_cmd->add_option("--out", run.out, "Run folder (default: runs/<scenario>-<policy>-seed<seed>)");
  run_cmd->add_option("--duration", run.duration_s, "Stop after S simulated seconds (default: every epoch)")
      ->check(Positive("a number of seconds"));
  run_cmd->add_option("--set", run.sets, "Override a scenario key, e.g. --set fleet.altitude_m=120 (repeatable)");
  run_cmd->add_flag("--quiet", run.quiet, "Print nothing but errors");
  run_cmd->add_flag("--no-report", run.no_report, "Skip report.html (the run's energy, data and box plots)");
  run_cmd->add_flag("--no-render", run.no_render, "Skip rendering the dataset (the captures are still recorded)");
  run_cmd->add_option("--test-frames", run.test_frames, "Held-out test frames per class in dataset/test")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  run_cmd->add_option("--dataset-format", run.dataset_format,
                      "Dataset layouts, comma-separated: imagefolder (always written: a folder a class), coco "
                      "(dataset/coco.json), yolo (dataset/yolo/)")
      ->capture_default_str();

  uavsim::app::AddScenarioCommand(app);

  std::string render_dir;
  engine::DatasetOptions render_options;
  CLI::App* render_cmd = app.add_subcommand("render", "Render a run's dataset again from its recorded captures");
  render_cmd->add_option("run_dir", render_dir, "Run folder written by uavsim run")->required()->check(CLI::ExistingDirectory);
  render_cmd->add_option("--width", render_options.width, "Frame width in pixels")->check(CLI::Range(8, 4096))->capture_default_str();
  render_cmd->add_option("--height", render_options.height, "Frame height in pixels")->check(CLI::Range(8, 4096))->capture_default_str();
  render_cmd->add_option("--out", render_options.out_dir, "Folder for dataset/ (default: the run folder)");
  render_cmd->add_option("--test-frames", render_options.test_frames_per_class, "Held-out test frames per class")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  bool render_quiet = false;
  render_cmd->add_flag("--quiet", render_quiet, "Print nothing but errors");
  std::string render_formats = "imagefolder";
  render_cmd->add_option("--dataset-format", render_formats,
                         "Dataset layouts, comma-separated: imagefolder (always written: a folder a class), coco "
                         "(dataset/coco.json), yolo (dataset/yolo/)")
      ->capture_default_str();

  std::string preset, speeds = "0:30:1";
  std::vector<std::string> power_sets;
  CLI::App* power_cmd = app.add_subcommand("power", "Print the rotary-wing power model as CSV speed_mps,power_w");
  power_cmd->add_option("--preset", preset, "Parameter preset: default, paper-printed, zeng2019 (default: the scenario's)");
  power_cmd->add_option("--speeds", speeds, "Speeds A:B:STEP in m/s")->capture_default_str();
  power_cmd->add_option("--set", power_sets, "Override a scenario key, e.g. --set power.thrust_coupled=true "
                                             "(level flight: thrust balances weight and drag)");

  ScheduleArgs schedule;
  CLI::App* schedule_cmd = app.add_subcommand("schedule", "Print one scheduling decision for a state file as JSON");
  schedule_cmd->add_option("--state", schedule.state_file, "State JSON (the format of states/epoch_<k>.json)")->required();
  schedule_cmd->add_option("--policy", schedule.policy, "Policy: " + NameList("", scheduler::PolicyNames()));
  schedule_cmd->add_option("--epsilon", schedule.epsilon, "Weight on R_data in [0, 1] (default: the policy's own)");
  schedule_cmd->add_option("--reward", schedule.reward, "Reward: " + NameList("", scheduler::RewardNames()));
  schedule_cmd->add_option("--seed", schedule.seed, "Seed of comp3's random matching")->capture_default_str();
  schedule_cmd->add_option("--time-budget", schedule.time_budget,
                           "Seconds per decision, as a deterministic node limit of the search (docs/scheduler.md section 11)")
      ->capture_default_str();

  bool bench_json = false;
  int bench_uavs = uavsim::bench::kPaperBenchUavs;
  std::optional<double> bench_seconds;
  std::optional<int> bench_repeats;
  CLI::App* bench_cmd = app.add_subcommand("bench", "Benchmarks that print ratios against a baseline run in the same process");
  bench_cmd->require_subcommand(1);
  CLI::App* bench_physics = bench_cmd->add_subcommand("physics", "A run with policy proposed (uavsim run --no-render --no-report) against a raw Bullet loop on the same bodies");
  bench_physics->add_flag("--json", bench_json,
                          "Print one JSON object: sim_rtf, raw_bullet_rtf, ratio, uavs, simulated_s, decisions, charging_sessions, "
                          "contents_delivered");
  bench_physics->add_option("--uavs", bench_uavs,
                            "Fleet size M: 10 flies the paper scenario; any other M a generated city-like one (random "
                            "trajectories, max(1, M / 10) towers on a grid with 5 panels, a 1250 sqrt(M / 10) m map)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  bench_physics->add_option("--seconds", bench_seconds,
                            "Simulated seconds per timed run (default: 1800 for 10 UAVs, three epochs; otherwise 620, the "
                            "decisions at 0 s and 600 s and 20 s of the flights the second starts)")
      ->check(Positive("a number of seconds"));
  bench_physics->add_option("--repeats", bench_repeats, "Timed runs of each loop, medians reported (default: 5 for 10 UAVs, otherwise 3)")
      ->check(CLI::Range(1, 100));

  TrainArgs train;
  CLI::App* train_cmd = app.add_subcommand(
      "train", "Train every tower's classifier on the frames it received; write training.json and print the table");
  train_cmd->add_option("run_dir", train.run_dir, "Run folder with a rendered dataset")->required();
  train_cmd->add_option("--model", train.options.model, "cnn (small, the CPU default), resnet18, resnet50, vgg16")
      ->capture_default_str();
  train_cmd->add_option("--width", train.options.width, "Channel multiplier of the network (1: as published)")
      ->check(Positive("a width"))->capture_default_str();
  train_cmd->add_option("--input-size", train.input_size, "Input pixels a side (default: 96 for cnn, 224 for the others)")
      ->check(CLI::Range(8, 1024));
  train_cmd->add_option("--epochs", train.options.epochs, "Epochs (the paper: 20)")->check(CLI::Range(1, 10000))->capture_default_str();
  train_cmd->add_option("--batch", train.options.batch, "Batch size (the paper: 77)")->check(CLI::Range(1, 100000))->capture_default_str();
  train_cmd->add_option("--lr", train.options.lr, "Adam's learning rate at the first batch")->check(Positive("a learning rate"))->capture_default_str();
  train_cmd->add_option("--lr-schedule", train.options.lr_schedule, "cosine (from --lr down to 0 over the training) or constant")
      ->check(CLI::IsMember({"cosine", "constant"}))->capture_default_str();
  train_cmd->add_option("--threads", train.options.threads, "CPU threads (default: all cores); the same count gives the same numbers")
      ->check(CLI::Range(1, 1024));
  train_cmd->add_option("--seed", train.options.seed, "Seed of the weights, the batch order and the augmentation")->capture_default_str();
  train_cmd->add_flag("--no-augment", train.no_augment, "Train on the frames as they are (no random flips and quarter turns)");
  train_cmd->add_option("--curve", train.curve,
                        "Learning curve instead: train on the first N of a seeded shuffle of the pool, for each N of "
                        "a list like 50,100,200,500,1000,2000; writes learning_curve.json");
  train_cmd->add_option("--pool", train.pools, "ImageFolder root(s) of the curve's training pool (default: the run's "
                                               "delivered and undelivered frames)")->check(CLI::ExistingDirectory);
  train_cmd->add_flag("--quiet", train.quiet, "Print nothing but errors");

  CompareArgs compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "Fly the policies over the same seeds, train the towers, and write report.html with the paper's figures");
  compare_cmd->add_option("scenario", compare.scenario,
                          "Scenario TOML laid over the paper's, or a built-in scenario: paper (the default), city")
      ->check(ScenarioFileOrName());
  compare_cmd->add_option("--policies", compare.policies, "Policies, comma-separated")->capture_default_str();
  compare_cmd->add_option("--seeds", compare.seeds, "Seeds per policy: the scenario's seed and the next ones")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  compare_cmd->add_flag("--no-train", compare.no_train, "Skip datasets and training (energy, data and fairness only)");
  compare_cmd->add_option("--out", compare.out, "Output folder (default: runs/compare-<scenario>)");
  compare_cmd->add_option("--duration", compare.duration_s, "Stop each run after S simulated seconds (default: every epoch)")
      ->check(Positive("a number of seconds"));
  compare_cmd->add_option("--set", compare.sets, "Override a scenario key in every run (repeatable)");
  compare_cmd->add_option("--model", compare.model, "Tower model: cnn (CPU default), resnet18, resnet50, vgg16")
      ->check(CLI::IsMember(uavsim::learning::ModelNames()))->capture_default_str();
  compare_cmd->add_option("--epochs", compare.epochs, "Training epochs (the paper: 20)")->check(CLI::Range(1, 10000))->capture_default_str();
  compare_cmd->add_option("--threads", compare.threads, "Training threads (default: all cores)")->check(CLI::Range(1, 1024));
  compare_cmd->add_option("--test-frames", compare.test_frames, "Held-out test frames per class")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  compare_cmd->add_flag("--quiet", compare.quiet, "Print nothing but errors");

  bool scheduler_json = false;
  int scheduler_repeats = 5;
  CLI::App* bench_scheduler = bench_cmd->add_subcommand("scheduler", "Exact, brute-force, large-fleet and lookahead decision latency");
  bench_scheduler->add_flag("--json", scheduler_json,
                            "Print one JSON object: exact_10x5_ms, bruteforce_10x5_ms, exact_20x10_ms, large_1000x100_ms, large_gap, "
                            "lookahead_10x5_ms, exact_10x5_paper_ms, bruteforce_precomputed_10x5_ms, large_gap_mean, "
                            "instances, warmup_calls, timed_samples");
  bench_scheduler->add_option("--repeats", scheduler_repeats, "Seeded instances per figure (medians are reported)")
      ->check(CLI::Range(1, 1000))->capture_default_str();

  bool render_json = false;
  uavsim::bench::RenderBenchOptions render_bench;
  CLI::App* bench_render = bench_cmd->add_subcommand(
      "render", "Frames per second drawn (against a raw OSMesa loop) and written as a dataset, vision real-time factor, video frames per second");
  bench_render->add_flag(
      "--json", render_json,
      "Print one JSON object: dataset_fps_224, raw_osmesa_fps, ratio, vision_rtf, "
      "vision_physics_rtf, vision_ratio, video_fps, render_fps_224, dataset_ratio, dataset_frames, "
      "dataset_test_frames, dataset_test_renders");
  bench_render->add_option("--frames", render_bench.frames, "Frames drawn alone per timed run")
      ->check(CLI::Range(10, 100000))->capture_default_str();
  bench_render->add_option("--dataset-seconds", render_bench.dataset_seconds, "Simulated seconds of the run whose dataset is written")
      ->check(CLI::Range(60.0, 6000.0))->capture_default_str();
  bench_render->add_option("--dataset-test-frames", render_bench.dataset_test_frames, "Held-out test frames per class of each written dataset")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  bench_render->add_option("--vision-seconds", render_bench.vision_seconds, "Simulated seconds per timed vision run")
      ->check(CLI::Range(1.0, 6000.0))->capture_default_str();
  bench_render->add_option("--video-frames", render_bench.video_frames, "Video frames per timed video")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  bench_render->add_option("--repeats", render_bench.repeats, "Timed runs of each loop (medians are reported)")
      ->check(CLI::Range(1, 100))->capture_default_str();

  bool train_json = false;
  uavsim::bench::TrainBenchOptions train_bench;
  train_bench.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* bench_train = bench_cmd->add_subcommand("train", "Tower-classifier training samples per second against a bare libtorch loop");
  bench_train->add_flag("--json", train_json, "Print one JSON object: model, input_size, threads, samples_per_s, bare_samples_per_s, ratio");
  bench_train->add_option("--model", train_bench.model, "cnn, resnet18, resnet50, vgg16")
      ->check(CLI::IsMember(uavsim::learning::ModelNames()))->capture_default_str();
  bench_train->add_option("--samples", train_bench.samples, "Samples per timed run")->check(CLI::Range(77, 1000000))->capture_default_str();
  bench_train->add_option("--threads", train_bench.threads, "CPU threads")->check(CLI::Range(1, 1024))->capture_default_str();
  bench_train->add_option("--repeats", train_bench.repeats, "Timed runs of each loop (medians are reported)")
      ->check(CLI::Range(1, 100))->capture_default_str();

  try {
    app.parse(argc, argv);
    if (*run_cmd) return Run(run);
    if (*power_cmd) return Power(preset, speeds, power_sets);
    if (*schedule_cmd) return Schedule(schedule);
    if (*train_cmd) return Train(train);
    if (*compare_cmd) return Compare(compare);
    if (*render_cmd) {
      render_options.formats = DatasetFormats(render_formats);
      RenderDataset(render_dir, render_options, render_quiet);
      return 0;
    }
    if (*bench_physics) return BenchPhysics(bench_json, bench_uavs, bench_seconds, bench_repeats);
    if (*bench_scheduler) return BenchScheduler(scheduler_json, scheduler_repeats);
    if (*bench_render) return BenchRender(render_json, render_bench);
    if (*bench_train) return BenchTrain(train_json, train_bench);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const engine::ScenarioError& e) {
    std::cerr << "uavsim: " << e.what() << "\n";
    return kBadInput;
  } catch (const engine::RunFolderError& e) {
    std::cerr << "uavsim: " << e.what() << "\n";
    return kBadInput;
  } catch (const UsageError& e) {
    std::cerr << "uavsim: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "uavsim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
