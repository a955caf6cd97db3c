// `uavsim bench physics|scheduler|render|train`: benchmarks that print ratios against a baseline
// run in the same process.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "cli.h"
#include "commands.h"
#include "uavsim/bench/physics_bench.h"
#include "uavsim/bench/python_bench.h"
#include "uavsim/bench/render_bench.h"
#include "uavsim/bench/scheduler_bench.h"
#include "uavsim/bench/train_bench.h"
#include "uavsim/learning/training_run.h"
#include "uavsim/render/video_writer.h"

namespace uavsim::app {
namespace {

void BenchPhysics(bool json, int uavs, std::optional<double> seconds_given, std::optional<int> repeats_given,
                  bool realistic) {
  const double seconds = seconds_given.value_or(uavsim::bench::DefaultPhysicsBenchSeconds(uavs));
  const int repeats = repeats_given.value_or(uavsim::bench::DefaultPhysicsBenchRepeats(uavs));
  if (!json) {
    std::fprintf(stderr,
                 "bench physics: %d UAVs, %d x (uavsim run --no-render --no-report, raw Bullet) "
                 "over %.0f s simulated...\n",
                 uavs, repeats, seconds);
  }
  const uavsim::bench::PhysicsBenchResult r =
      uavsim::bench::RunPhysicsBench(uavs, seconds, repeats, realistic);
  if (json) {
    std::printf(
        "{\"sim_rtf\": %.2f, \"raw_bullet_rtf\": %.2f, \"ratio\": %.4f, \"uavs\": %d, "
        "\"simulated_s\": %.1f, \"decisions\": %d, "
        "\"charging_sessions\": %d, \"contents_delivered\": %d, \"realistic\": %s}\n",
        r.sim_rtf, r.raw_bullet_rtf, r.ratio, r.uavs, r.simulated_s, r.decisions,
        r.charging_sessions, r.contents_delivered, realistic ? "true" : "false");
  } else {
    if (r.uavs == uavsim::bench::kPaperBenchUavs) {
      std::printf(
          "physics benchmark: the paper scenario as uavsim run --no-render --no-report runs it, "
          "policy proposed, "
          "10 UAVs, 240 Hz physics, 48 Hz control, %.0f s simulated (%ld steps), median of %d\n",
          r.simulated_s, r.steps, r.repeats);
    } else {
      std::printf(
          "physics benchmark: a generated city-like scenario (random trajectories, %d towers on a "
          "grid with %d panels, "
          "%.2f km map) as uavsim run --no-render --no-report runs it, policy proposed, %d UAVs, "
          "240 Hz physics, "
          "48 Hz control, %.0f s simulated (%ld steps), median of %d\n",
          r.towers, r.panels, r.map_size_m / 1000.0, r.uavs, r.simulated_s, r.steps, r.repeats);
    }
    std::printf(
        "  simulator   %8.1fx real time (%d decisions, %d landings to charge, %d contents "
        "delivered, "
        "records written)\n",
        r.sim_rtf, r.decisions, r.charging_sessions, r.contents_delivered);
    std::printf("  raw Bullet  %8.1fx real time (%d bare bodies, applied forces)\n",
                r.raw_bullet_rtf, r.uavs);
    if (realistic) std::printf("  with the realistic preset's energy models and wind (assets/scenarios/realistic.toml)\n");
    std::printf("  ratio       %8.3f\n", r.ratio);
  }
  return;
}

void BenchScheduler(bool json, int repeats) {
  if (!json) std::fprintf(stderr, "bench scheduler: %d seeded instances per figure...\n", repeats);
  const uavsim::bench::SchedulerBenchResult r = uavsim::bench::RunSchedulerBench(repeats);
  if (json) {
    std::printf(
        "{\"exact_10x5_ms\": %.4f, \"bruteforce_10x5_ms\": %.3f, \"exact_20x10_ms\": %.3f, "
        "\"large_1000x100_ms\": %.3f, \"large_gap\": %.6f, \"lookahead_10x5_ms\": %.3f, "
        "\"exact_10x5_paper_ms\": %.4f, \"bruteforce_precomputed_10x5_ms\": %.3f, "
        "\"large_gap_mean\": %.6f, "
        "\"proposed_1000x100_ms\": %.3f, \"proposed_1000x100_gap\": %.6f, "
        "\"proposed_1000x100_gap_worst\": %.6f, "
        "\"instances\": %d, \"warmup_calls\": %d, \"timed_samples\": %d}\n",
        r.exact_10x5_ms, r.bruteforce_10x5_ms, r.exact_20x10_ms, r.large_1000x100_ms, r.large_gap,
        r.lookahead_10x5_ms, r.exact_10x5_paper_ms, r.bruteforce_precomputed_10x5_ms,
        r.large_gap_mean, r.proposed_1000x100_ms, r.proposed_1000x100_gap,
        r.proposed_1000x100_gap_worst, r.repeats, r.warmup_calls, r.timed_samples);
    return;
  }
  std::printf(
      "scheduler benchmark: per instance %d warm-up calls, then the median of %d timed samples; "
      "the median "
      "over %d seeded paper-like instances\n",
      r.warmup_calls, r.timed_samples, r.repeats);
  std::printf("  exact 10 x 5            %10.4f ms   (paper reward %.4f ms)\n", r.exact_10x5_ms,
              r.exact_10x5_paper_ms);
  std::printf(
      "  brute force 10 x 5      %10.3f ms   (%.0fx the exact solver; 63,591 matchings, per-pair "
      "energies "
      "precomputed)\n",
      r.bruteforce_precomputed_10x5_ms, r.bruteforce_precomputed_10x5_ms / r.exact_10x5_ms);
  std::printf(
      "  SolveBruteForce 10 x 5  %10.3f ms   (the tests' reference: Predict and Reward for every "
      "matching)\n",
      r.bruteforce_10x5_ms);
  std::printf("  exact 20 x 10           %10.3f ms\n", r.exact_20x10_ms);
  std::printf("  large fleet 1000 x 100  %10.3f ms\n", r.large_1000x100_ms);
  std::printf("  large-fleet gap         %10.4f %% worst, %.4f %% mean (%s)\n", 100.0 * r.large_gap,
              100.0 * r.large_gap_mean, r.large_gap_instances.c_str());
  std::printf("  lookahead 10 x 5        %10.3f ms\n", r.lookahead_10x5_ms);
  std::printf(
      "  proposed 1000 x 100     %10.3f ms   (1 s budget; proven gap %.2f %% median, %.2f %% "
      "worst)\n",
      r.proposed_1000x100_ms, 100.0 * r.proposed_1000x100_gap,
      100.0 * r.proposed_1000x100_gap_worst);
  return;
}

void BenchTrain(bool json, const uavsim::bench::TrainBenchOptions& options) {
  if (!json)
    std::fprintf(stderr, "bench train: %d x (uavsim's loop, bare libtorch) over %d samples...\n",
                 options.repeats, options.samples);
  const uavsim::bench::TrainBenchResult r = uavsim::bench::RunTrainBench(options);
  if (json) {
    std::printf(
        "{\"model\": \"%s\", \"input_size\": %d, \"threads\": %d, \"samples_per_s\": %.1f, "
        "\"bare_samples_per_s\": %.1f, \"ratio\": %.4f}\n",
        r.model.c_str(), r.input_size, r.threads, r.samples_per_s, r.bare_samples_per_s, r.ratio);
    return;
  }
  std::printf(
      "training benchmark: %s at %d x %d, Adam, batch 77, %d thread(s), %d samples a run, median "
      "of %d\n",
      r.model.c_str(), r.input_size, r.input_size, r.threads, r.samples, r.repeats);
  std::printf(
      "  uavsim        %8.1f samples/s  (shuffled batches, flips and turns, loss and accuracy)\n",
      r.samples_per_s);
  std::printf("  bare libtorch %8.1f samples/s  (the same network on one fixed batch)\n",
              r.bare_samples_per_s);
  std::printf("  ratio         %8.3f\n", r.ratio);
  return;
}

void BenchRender(bool json, const uavsim::bench::RenderBenchOptions& options) {
  if (!json) {
    std::fprintf(stderr,
                 "bench render: %d x (renderer over %d frames, raw OSMesa, the dataset of a %.0f s "
                 "run, %.0f s "
                 "flown with and without cameras, %d-frame video)...\n",
                 options.repeats, options.frames, options.dataset_seconds, options.vision_seconds,
                 options.video_frames);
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
    return;
  }
  std::printf("render benchmark on the paper scene, median of %d\n", r.repeats);
  std::printf("(a) nadir 224 x 224 frames (RGB + segmentation)\n");
  std::printf(
      "  renderer     %8.1f frames/s  (%d frames drawn alone, %.0f triangles, %.0f draw calls a "
      "frame)\n",
      r.render_fps_224, r.frames, r.triangles_per_frame, r.draw_calls_per_frame);
  std::printf(
      "  raw OSMesa   %8.1f frames/s  (the same triangles, one shader, one draw, the same "
      "read-back)\n",
      r.raw_osmesa_fps);
  std::printf("  ratio        %8.3f\n", r.ratio);
  std::printf(
      "  dataset      %8.1f frames/s  (the dataset of a %.0f s run: %d content and %d test frames, "
      "%d test "
      "renders,\n               labelled, PNG, manifest, set-up included; %.3f of the renderer "
      "alone)\n",
      r.dataset_fps_224, r.dataset_seconds, r.dataset_frames, r.dataset_test_frames,
      r.dataset_test_renders, r.dataset_ratio);
  std::printf(
      "(b) gym-pybullet-drones' vision conditions: 10 UAVs, 240 Hz physics, 48 Hz control, policy "
      "none, "
      "%.0f s simulated;\n    every UAV's camera 64 x 48 RGB + depth + segmentation at 24 frames/s "
      "(%ld frames)\n",
      r.vision_seconds, r.vision_frames);
  std::printf(
      "  with cameras %8.2fx real time  (gym-pybullet-drones publishes 0.2x for 5 drones)\n",
      r.vision_rtf);
  std::printf("  physics only %8.2fx real time  (the same simulation, no cameras)\n",
              r.vision_physics_rtf);
  std::printf("  ratio        %8.3f\n", r.vision_ratio);
  std::printf(
      "(c) uavsim run --video: %d frames of the overview camera at 1280 x 720 with the HUD, H.264, "
      "set-up "
      "included\n",
      r.video_frames);
  std::printf("  video        %8.2f frames/s  (rendered, painted and encoded)\n", r.video_fps);
  std::printf("on %s\n", r.renderer.c_str());
  return;
}

struct PhysicsBenchArgs {
  bool json = false;
  int uavs = uavsim::bench::kPaperBenchUavs;
  std::optional<double> seconds;
  std::optional<int> repeats;
  bool realistic = false;
};

struct SchedulerBenchArgs {
  bool json = false;
  int repeats = 5;
};

struct RenderBenchArgs {
  bool json = false;
  uavsim::bench::RenderBenchOptions options;
};

struct TrainBenchArgs {
  bool json = false;
  uavsim::bench::TrainBenchOptions options;
};

void AddPhysicsBench(CLI::App& bench) {
  auto args = std::make_shared<PhysicsBenchArgs>();
  PhysicsBenchArgs& a = *args;
  CLI::App* bench_physics =
      bench.add_subcommand("physics",
                           "A run with policy proposed (uavsim run --no-render --no-report) "
                           "against a raw Bullet loop on the same bodies");
  bench_physics->add_flag("--json", a.json,
                          "Print one JSON object: sim_rtf, raw_bullet_rtf, ratio, uavs, "
                          "simulated_s, decisions, charging_sessions, "
                          "contents_delivered");
  bench_physics
      ->add_option(
          "--uavs", a.uavs,
          "Fleet size M: 10 flies the paper scenario; any other M a generated city-like one "
          "(random "
          "trajectories, max(1, M / 10) towers on a grid with 5 panels, a 1250 sqrt(M / 10) m map)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bench_physics
      ->add_option("--seconds", a.seconds,
                   "Simulated seconds per timed run (default: 1800 for 10 UAVs, three epochs; "
                   "otherwise 620, the "
                   "decisions at 0 s and 600 s and 20 s of the flights the second starts)")
      ->check(Positive("a number of seconds"));
  bench_physics
      ->add_option(
          "--repeats", a.repeats,
          "Timed runs of each loop, medians reported (default: 5 for 10 UAVs, otherwise 3)")
      ->check(CLI::Range(1, 100));
  bench_physics->add_flag("--realistic", a.realistic,
                          "Lay the realistic preset's energy models over the scenario: the ECM battery, "
                          "CC-CV, the drivetrain, uploads, wind with turbulence and gusts");
  bench_physics->callback(
      [args] { BenchPhysics(args->json, args->uavs, args->seconds, args->repeats, args->realistic); });
}

void AddSchedulerBench(CLI::App& bench) {
  auto args = std::make_shared<SchedulerBenchArgs>();
  SchedulerBenchArgs& a = *args;
  CLI::App* bench_scheduler = bench.add_subcommand(
      "scheduler", "Exact, brute-force, large-fleet and lookahead decision latency");
  bench_scheduler->add_flag(
      "--json", a.json,
      "Print one JSON object: exact_10x5_ms, bruteforce_10x5_ms, exact_20x10_ms, "
      "large_1000x100_ms, large_gap, "
      "lookahead_10x5_ms, exact_10x5_paper_ms, bruteforce_precomputed_10x5_ms, large_gap_mean, "
      "instances, warmup_calls, timed_samples");
  bench_scheduler
      ->add_option("--repeats", a.repeats, "Seeded instances per figure (medians are reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_scheduler->callback([args] { BenchScheduler(args->json, args->repeats); });
}

void AddRenderBench(CLI::App& bench) {
  auto args = std::make_shared<RenderBenchArgs>();
  RenderBenchArgs& a = *args;
  CLI::App* bench_render =
      bench.add_subcommand("render",
                           "Frames per second drawn (against a raw OSMesa loop) and written as a "
                           "dataset, vision real-time factor, video frames per second");
  bench_render->add_flag(
      "--json", a.json,
      "Print one JSON object: dataset_fps_224, raw_osmesa_fps, ratio, vision_rtf, "
      "vision_physics_rtf, vision_ratio, video_fps, render_fps_224, dataset_ratio, dataset_frames, "
      "dataset_test_frames, dataset_test_renders");
  bench_render->add_option("--frames", a.options.frames, "Frames drawn alone per timed run")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  bench_render
      ->add_option("--dataset-seconds", a.options.dataset_seconds,
                   "Simulated seconds of the run whose dataset is written")
      ->check(CLI::Range(60.0, 6000.0))
      ->capture_default_str();
  bench_render
      ->add_option("--dataset-test-frames", a.options.dataset_test_frames,
                   "Held-out test frames per class of each written dataset")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  bench_render
      ->add_option("--vision-seconds", a.options.vision_seconds,
                   "Simulated seconds per timed vision run")
      ->check(CLI::Range(1.0, 6000.0))
      ->capture_default_str();
  bench_render->add_option("--video-frames", a.options.video_frames, "Video frames per timed video")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  bench_render
      ->add_option("--repeats", a.options.repeats, "Timed runs of each loop (medians are reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bench_render->callback([args] { BenchRender(args->json, args->options); });
}

void AddTrainBench(CLI::App& bench) {
  auto args = std::make_shared<TrainBenchArgs>();
  TrainBenchArgs& a = *args;
  a.options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* bench_train = bench.add_subcommand(
      "train", "Tower-classifier training samples per second against a bare libtorch loop");
  bench_train->add_flag("--json", a.json,
                        "Print one JSON object: model, input_size, threads, samples_per_s, "
                        "bare_samples_per_s, ratio");
  bench_train->add_option("--model", a.options.model, "cnn, resnet18, resnet50, vgg16")
      ->check(CLI::IsMember(uavsim::learning::ModelNames()))
      ->capture_default_str();
  bench_train->add_option("--samples", a.options.samples, "Samples per timed run")
      ->check(CLI::Range(77, 1000000))
      ->capture_default_str();
  bench_train->add_option("--threads", a.options.threads, "CPU threads")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  bench_train
      ->add_option("--repeats", a.options.repeats, "Timed runs of each loop (medians are reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bench_train->callback([args] { BenchTrain(args->json, args->options); });
}

void AddPythonBench(CLI::App& bench) {
  auto json = std::make_shared<bool>(false);
  auto options = std::make_shared<uavsim::bench::PythonBenchOptions>();
  CLI::App* bench_python = bench.add_subcommand(
      "python", "The paper scenario stepped from the Python module against the same flight in the program");
  bench_python->add_flag("--json", *json,
                         "Print one JSON object: cli_s, python_s, ratio, simulated_s, repeats, vec_envs, "
                         "vec_fast_epochs_per_s, vec_physical_epochs_per_s, vec_fast_ratio");
  bench_python->add_option("--seconds", options->seconds, "Simulated seconds of each flight")
      ->check(CLI::Range(60.0, 6000.0))
      ->capture_default_str();
  bench_python->add_option("--repeats", options->repeats, "Timed flights of each (medians are reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bench_python->add_option("--vec-envs", options->vec_envs, "Environments of the SchedulingVecEnv timed")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  bench_python->add_option("--vec-seconds", options->vec_seconds, "Wall time each of its modes is stepped [s]")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  bench_python->callback([json, options] {
    if (!*json) std::fprintf(stderr, "bench python: %d flights of %.0f s each way...\n", options->repeats, options->seconds);
    const uavsim::bench::PythonBenchResult r = uavsim::bench::RunPythonBench(*options);
    if (*json) {
      std::printf("{\"cli_s\": %.6f, \"python_s\": %.6f, \"ratio\": %.6f, \"simulated_s\": %.1f, \"repeats\": %d, "
                  "\"vec_envs\": %d, \"vec_fast_epochs_per_s\": %.1f, \"vec_physical_epochs_per_s\": %.3f, "
                  "\"vec_fast_ratio\": %.1f}\n",
                  r.cli_s, r.python_s, r.ratio, r.simulated_s, r.repeats, r.vec_envs, r.vec_fast_epochs_per_s,
                  r.vec_physical_epochs_per_s, r.vec_fast_epochs_per_s / r.vec_physical_epochs_per_s);
      return;
    }
    std::printf("python benchmark: %.0f s of the paper scenario, medians of %d flights\n", r.simulated_s, r.repeats);
    std::printf("  uavsim run --no-render  %8.3f s\n", r.cli_s);
    std::printf("  Python run_until        %8.3f s   (module from %s)\n", r.python_s, r.module_dir.c_str());
    std::printf("  ratio                   %8.3f\n", r.ratio);
    std::printf("SchedulingVecEnv(%d) of the paper, epochs a second summed over its environments\n", r.vec_envs);
    std::printf("  fast=True               %8.1f\n", r.vec_fast_epochs_per_s);
    std::printf("  physical                %8.3f\n", r.vec_physical_epochs_per_s);
    std::printf("  ratio                   %8.1f\n", r.vec_fast_epochs_per_s / r.vec_physical_epochs_per_s);
  });
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand(
      "bench", "Benchmarks that print ratios against a baseline run in the same process");
  bench->require_subcommand(1);
  AddPhysicsBench(*bench);
  AddSchedulerBench(*bench);
  AddRenderBench(*bench);
  AddTrainBench(*bench);
  AddPythonBench(*bench);
}

}  // namespace uavsim::app
