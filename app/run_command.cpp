// `uavsim run` (a scenario into a run folder) and `uavsim render` (a run folder's dataset again).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "uavsim/engine/run.h"
#include "uavsim/pipeline/compare.h"
#include "uavsim/pipeline/dataset_run.h"
#include "uavsim/pipeline/run_video.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/render/detection_labels.h"
#include "uavsim/render/video_writer.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/reward.h"

namespace uavsim::app {
namespace {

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
  bool force = false;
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
void RenderDataset(const std::filesystem::path& run_dir, const pipeline::DatasetOptions& options,
                   bool quiet) {
  if (!quiet) std::fprintf(stderr, "rendering the dataset of %s ...\n", run_dir.c_str());
  const uavsim::render::DatasetSummary d = pipeline::RenderRunDataset(run_dir, options);
  if (quiet) return;
  const std::filesystem::path out =
      pipeline::DatasetParent(run_dir, options) / records::kDatasetDir;
  std::printf(
      "dataset written to %s: %d frames (default %d, smoke %d, fire %d) and %d held-out test "
      "frames "
      "in %.1f s (%.0f frames/s)\n",
      out.c_str(), d.frames, d.per_class[0], d.per_class[1], d.per_class[2], d.test_frames,
      d.render_s, (d.frames + d.test_frames) / std::max(d.render_s, 1e-9));
}

void Run(const RunArgs& a) {
  // --policy, --epsilon and --reward are the scenario's [scheduler] keys, checked the same way.
  std::vector<engine::ScenarioOverride> flags;
  if (!a.policy.empty()) flags.push_back({"scheduler.policy", a.policy, "--policy " + a.policy});
  if (!a.epsilon.empty())
    flags.push_back({"scheduler.epsilon", a.epsilon, "--epsilon " + a.epsilon});
  if (!a.reward.empty()) flags.push_back({"scheduler.reward", a.reward, "--reward " + a.reward});
  const engine::Scenario scenario = LoadScenario(a.scenario, a.sets, ParseSeed(a.seed_text), flags);
  pipeline::DatasetOptions dataset;
  dataset.test_frames_per_class = a.test_frames;
  dataset.formats = DatasetFormats(a.dataset_format);
  engine::RunOptions options;
  options.duration_s = a.duration_s;
  options.dump_states = a.dump_states;
  std::optional<pipeline::RunVideoRecorder> videos;
  if (a.video || a.onboard_video) {
    try {
      videos.emplace(scenario, a.video, a.onboard_video);
    } catch (const std::invalid_argument& e) {
      throw UsageError("--onboard-video " + std::to_string(*a.onboard_video) + ": " + e.what());
    }
    options.recorders.push_back(&*videos);
    uavsim::render::VideoWriter::QuietLibraryLogs();
  }
  options.out_dir = a.out.empty() ? std::filesystem::path("runs") /
                                        (scenario.name + "-" + scenario.scheduling.policy +
                                         "-seed" + std::to_string(scenario.seed))
                                  : std::filesystem::path(a.out);
  const double duration = a.duration_s > 0.0 ? a.duration_s : scenario.plan.duration_s();
  ClaimOutput(options.out_dir, "run", "--out " + options.out_dir.string(), a.force, Restart::kRefuse, a.quiet);
  engine::RunResult result;
  {
    ProgressLine progress(!a.quiet, duration);
    result = engine::RunToFolder(
        scenario, options, [&progress](const engine::Simulation& sim) { progress.Update(sim); });
  }
  if (!a.quiet) {
    std::printf(
        "run written to %s: %.0f s simulated in %.2f s (%.0fx real time), %d/%d UAVs alive%s%s%s\n",
        options.out_dir.c_str(), result.sim_time_s, result.wall_time_s,
        result.sim_time_s / result.wall_time_s, result.uavs_alive, scenario.uav_count(),
        result.deaths.empty() ? "" : " (dead: ", result.deaths.c_str(), result.deaths.empty() ? "" : ")");
  }
  if (!a.no_render) RenderDataset(options.out_dir, dataset, a.quiet);
  if (!a.no_report) pipeline::WriteRunReport(options.out_dir);
  FinishOutput(options.out_dir);
  if (a.quiet) return;
  // Where to look, last, so that it is what a terminal shows when the run ends.
  const auto show = [&](const char* what, const std::filesystem::path& path) {
    if (std::filesystem::exists(path)) std::printf("  %-8s %s\n", what, path.c_str());
  };
  std::printf("run folder %s\n", options.out_dir.c_str());
  show("report", options.out_dir / "report.html");
  show("dataset", options.out_dir / records::kDatasetDir);
  show("video", options.out_dir / "video.mp4");
  if (a.onboard_video)
    show("onboard", options.out_dir / ("onboard_" + std::to_string(*a.onboard_video) + ".mp4"));
  return;
}

struct RenderArgs {
  std::string dir;
  pipeline::DatasetOptions options;
  bool quiet = false;
  bool force = false;
  std::string formats = "imagefolder";
};

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  RunArgs& run = *args;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Simulate one run of a scenario (default: the paper's) into a run folder");
  run_cmd
      ->add_option(
          "scenario", run.scenario,
          "Scenario TOML laid over the paper's, or a built-in scenario: paper (the default), city "
          "(1,000 UAVs, 100 towers), realistic (the paper's with a LiPo pack, CC-CV charging and wind)")
      ->check(ScenarioFileOrName());
  run_cmd->add_option(
      "--policy", run.policy,
      "Scheduling policy: " + NameList("none (no charging)", scheduler::PolicyNames()) +
          ", or py:FILE.py, a Python file defining decide(state) (docs/python.md)");
  run_cmd->add_option("--epsilon", run.epsilon,
                      "Weight on R_data in [0, 1] (default: the policy's own)");
  run_cmd->add_option("--reward", run.reward,
                      "Reward the policy optimizes: " + NameList("", scheduler::RewardNames()));
  run_cmd->add_flag("--video", run.video,
                    "Write video.mp4: H.264 1280 x 720, 30 frames/s, 60x time, overview camera, "
                    "UAV markers and HUD");
  run_cmd->add_option(
      "--onboard-video", run.onboard_video,
      "Write onboard_<UAV>.mp4 from UAV <UAV>'s own camera (the uav id of telemetry.csv): "
      "H.264 640 x 480, 30 frames/s, 60x time");
  run_cmd->add_flag("--dump-states", run.dump_states,
                    "Write the scheduler's input of every epoch to states/epoch_<k>.json");
  run_cmd->add_option("--seed", run.seed_text,
                      "Seed of every random draw, 0 to 2^63 - 1 (overrides scenario.seed)");
  run_cmd->add_option("--out", run.out,
                      "Run folder (default: runs/<scenario>-<policy>-seed<seed>)");
  run_cmd
      ->add_option("--duration", run.duration_s,
                   "Stop after S simulated seconds (default: every epoch)")
      ->check(Positive("a number of seconds"));
  run_cmd->add_option("--set", run.sets,
                      "Override a scenario key, e.g. --set fleet.altitude_m=120 (repeatable)");
  run_cmd->add_flag("--quiet", run.quiet, "Print nothing but errors");
  run_cmd->add_flag("--force", run.force,
                    "Empty the run folder first, also one an interrupted run left incomplete "
                    "(docs/faults.md)");
  run_cmd->add_flag("--no-report", run.no_report,
                    "Skip report.html (the run's energy, data and box plots)");
  run_cmd->add_flag("--no-render", run.no_render,
                    "Skip rendering the dataset (the captures are still recorded)");
  run_cmd
      ->add_option("--test-frames", run.test_frames,
                   "Held-out test frames per class in dataset/test")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  run_cmd
      ->add_option(
          "--dataset-format", run.dataset_format,
          "Dataset layouts, comma-separated: imagefolder (always written: a folder a class), coco "
          "(dataset/coco.json), yolo (dataset/yolo/)")
      ->capture_default_str();
  run_cmd->callback([args] { Run(*args); });
}

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  RenderArgs& a = *args;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render a run's dataset again from its recorded captures");
  render_cmd->add_option("run_dir", a.dir, "Run folder written by uavsim run")
      ->required()
      ->check(CLI::ExistingDirectory);
  render_cmd->add_option("--width", a.options.width,
                         "Frame width in pixels, of every camera (default: each camera's, [[sensors]] of "
                         "the run's scenario)")
      ->check(CLI::Range(8, 4096));
  render_cmd->add_option("--height", a.options.height,
                         "Frame height in pixels, of every camera (default: each camera's)")
      ->check(CLI::Range(8, 4096));
  render_cmd->add_option("--out", a.options.out_dir,
                         "Folder for dataset/ (default: the run folder)");
  render_cmd
      ->add_option("--test-frames", a.options.test_frames_per_class,
                   "Held-out test frames per class")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  render_cmd->add_flag("--quiet", a.quiet, "Print nothing but errors");
  render_cmd->add_flag("--force", a.force,
                       "Render into a folder an interrupted render left incomplete (docs/faults.md)");
  render_cmd
      ->add_option(
          "--dataset-format", a.formats,
          "Dataset layouts, comma-separated: imagefolder (always written: a folder a class), coco "
          "(dataset/coco.json), yolo (dataset/yolo/)")
      ->capture_default_str();
  render_cmd->callback([args] {
    args->options.formats = DatasetFormats(args->formats);
    const std::filesystem::path out = pipeline::DatasetParent(args->dir, args->options);
    ClaimOutput(out, "render", args->options.out_dir.empty() ? "run folder " + args->dir : "--out " + out.string(),
                args->force, Restart::kRefuse, args->quiet);
    RenderDataset(args->dir, args->options, args->quiet);
    FinishOutput(out);
  });
}

}  // namespace uavsim::app
