// `uavsim train`: every tower's classifier on the frames it received, or a learning curve.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.h"
#include "commands.h"
#include "uavsim/engine/run.h"
#include "uavsim/learning/training_run.h"
#include "uavsim/pipeline/compare.h"
#include "uavsim/records/writing.h"

namespace uavsim::app {
namespace {

struct TrainArgs {
  std::string run_dir;
  uavsim::learning::TrainingOptions options;
  int input_size = 0;  // 0: the model's default
  bool no_augment = false;
  std::string curve;
  std::vector<std::string> pools;
  bool quiet = false;
  bool force = false;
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
      throw UsageError("--curve " + text +
                       ": expected frame counts > 0 separated by commas, e.g. 50,100,200");
    }
    sizes.push_back(n);
  }
  if (sizes.empty()) throw UsageError("--curve: expected at least one frame count");
  return sizes;
}

/// `uavsim train`: every tower's classifier, training.json and the paper's table; or, with
/// --curve, the learning curve into learning_curve.json.
void Train(TrainArgs a) {
  namespace learning = uavsim::learning;
  const std::vector<std::string> models = learning::ModelNames();
  if (std::find(models.begin(), models.end(), a.options.model) == models.end()) {
    std::string allowed;
    for (const std::string& m : models) allowed += (allowed.empty() ? "" : ", ") + m;
    throw UsageError("--model " + a.options.model + ": allowed: " + allowed);
  }
  a.options.input_size =
      a.input_size > 0 ? a.input_size : learning::DefaultInputSize(a.options.model);
  a.options.augment = !a.no_augment;
  if (a.options.threads == 0)
    a.options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::filesystem::path run_dir(a.run_dir);
  ClaimOutput(run_dir, "train", "run folder " + a.run_dir, a.force, Restart::kRefuse, a.quiet);
  TrainingBar bar(!a.quiet);
  try {
    if (!a.curve.empty()) {
      const std::vector<int> sizes = ParseSizes(a.curve);
      std::vector<std::filesystem::path> pools(a.pools.begin(), a.pools.end());
      int test_frames = 0;
      const auto points =
          learning::RunLearningCurve(run_dir, pools, sizes, a.options, &test_frames,
                                     [&](int epoch, std::int64_t done, std::int64_t total,
                                         const learning::EpochStats& running) {
                                       bar.Update(std::to_string(total) + " frames", epoch,
                                                  a.options.epochs, done, total, running);
                                     });
      records::WriteTextAtomically(run_dir / "learning_curve.json",
                                  learning::LearningCurveJson(points, a.options, test_frames));
      pipeline::WriteRunReport(run_dir);
      FinishOutput(run_dir);
      bar.Clear();
      if (a.quiet) return;
      std::printf("learning curve (%s, %d epochs, test set %d frames), written to %s\n",
                  a.options.model.c_str(), a.options.epochs, test_frames,
                  (run_dir / "learning_curve.json").c_str());
      std::printf("  frames  test accuracy  test loss\n");
      for (const auto& p : points)
        std::printf("  %6d  %11.1f %%  %9.3f\n", p.frames, 100.0 * p.test_accuracy, p.test_loss);
      return;
    }
    const learning::TrainingReport report = learning::TrainRunFolder(
        run_dir, a.options,
        [&](int tower, int towers, int epoch, std::int64_t done, std::int64_t total,
            const learning::EpochStats& running) {
          bar.Update("tower " + std::to_string(tower + 1) + "/" + std::to_string(towers), epoch,
                     a.options.epochs, done, total, running);
        });
    records::WriteTextAtomically(run_dir / "training.json", learning::TrainingJson(report));
    pipeline::WriteRunReport(run_dir);  // now with the training
    FinishOutput(run_dir);
    bar.Clear();
    if (a.quiet) return;
    std::printf("%s", learning::TrainingTable(report).c_str());
    std::printf("written to %s in %.1f s; report: %s\n", (run_dir / "training.json").c_str(),
                report.wall_s, (run_dir / "report.html").c_str());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return;
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  TrainArgs& train = *args;
  CLI::App* train_cmd = app.add_subcommand("train",
                                           "Train every tower's classifier on the frames it "
                                           "received; write training.json and print the table");
  train_cmd->add_option("run_dir", train.run_dir, "Run folder with a rendered dataset")
      ->required()
      ->check(CLI::ExistingDirectory);
  train_cmd
      ->add_option("--model", train.options.model,
                   "cnn (small, the CPU default), resnet18, resnet50, vgg16")
      ->capture_default_str();
  train_cmd
      ->add_option("--width", train.options.width,
                   "Channel multiplier of the network (1: as published)")
      ->check(Positive("a width"))
      ->capture_default_str();
  train_cmd
      ->add_option("--input-size", train.input_size,
                   "Input pixels a side (default: 96 for cnn, 224 for the others)")
      ->check(CLI::Range(8, 1024));
  train_cmd->add_option("--epochs", train.options.epochs, "Epochs (the paper: 20)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  train_cmd->add_option("--batch", train.options.batch, "Batch size (the paper: 77)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  train_cmd->add_option("--lr", train.options.lr, "Adam's learning rate at the first batch")
      ->check(Positive("a learning rate"))
      ->capture_default_str();
  train_cmd
      ->add_option("--lr-schedule", train.options.lr_schedule,
                   "cosine (from --lr down to 0 over the training) or constant")
      ->check(CLI::IsMember({"cosine", "constant"}))
      ->capture_default_str();
  train_cmd
      ->add_option("--threads", train.options.threads,
                   "CPU threads (default: all cores); the same count gives the same numbers")
      ->check(CLI::Range(1, 1024));
  train_cmd
      ->add_option("--seed", train.options.seed,
                   "Seed of the weights, the batch order and the augmentation")
      ->capture_default_str();
  train_cmd->add_flag("--no-augment", train.no_augment,
                      "Train on the frames as they are (no random flips and quarter turns)");
  train_cmd->add_option(
      "--curve", train.curve,
      "Learning curve instead: train on the first N of a seeded shuffle of the pool, for each N of "
      "a list like 50,100,200,500,1000,2000; writes learning_curve.json");
  train_cmd
      ->add_option("--pool", train.pools,
                   "ImageFolder root(s) of the curve's training pool (default: the run's "
                   "delivered and undelivered frames)")
      ->check(CLI::ExistingDirectory);
  train_cmd->add_flag("--quiet", train.quiet, "Print nothing but errors");
  train_cmd->add_flag("--force", train.force,
                      "Train in a run folder an interrupted training or render left incomplete "
                      "(docs/faults.md)");
  train_cmd->callback([args] { Train(*args); });
}

}  // namespace uavsim::app
