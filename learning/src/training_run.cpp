#include "uavsim/learning/training_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <algorithm>
#include <numeric>

#include <nlohmann/json.hpp>

#include "uavsim/records/run_folder.h"
#include "uavsim/world/random.h"

namespace uavsim::learning {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

/// The number of towers of a run, from its summary.json.
int TowerCount(const fs::path& run_dir) {
  const fs::path summary = run_dir / records::kSummaryJson;
  std::ifstream in(summary);
  if (!in) throw RunFolderError(run_dir.string() + ": not a run folder (no summary.json); make one with uavsim run");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return static_cast<int>(j.at("tower_frames").size());
  } catch (const nlohmann::json::exception& e) {
    throw RunFolderError(summary.string() + ": incomplete or malformed (" + e.what() + ")");
  }
}

ImageSet ReadSet(const fs::path& root, int size) {
  try {
    return ReadImageFolder(root, size);
  } catch (const TorchModuleError&) {
    throw;  // the installation's fault, not the folder's
  } catch (const std::runtime_error& e) {
    throw RunFolderError(e.what());
  }
}

ordered_json NumberOrNull(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

ordered_json OptionsJson(const TrainingOptions& o) {
  return {{"model", o.model}, {"width", o.width}, {"input_size", o.input_size}, {"epochs", o.epochs},
          {"batch", o.batch}, {"lr", o.lr},       {"lr_schedule", o.lr_schedule}, {"threads", o.threads},
          {"seed", o.seed},   {"augment", o.augment}, {"optimizer", "adam"}, {"loss", "cross_entropy"}};
}

ImageSet Subset(const ImageSet& set, const std::vector<std::int64_t>& index) {
  ImageSet out;
  out.size = set.size;
  const size_t image_bytes = 3 * static_cast<size_t>(set.size) * set.size;
  for (std::int64_t i : index) {
    const auto from = set.pixels.begin() + static_cast<std::ptrdiff_t>(i * image_bytes);
    out.pixels.insert(out.pixels.end(), from, from + static_cast<std::ptrdiff_t>(image_bytes));
    out.labels.push_back(set.labels[static_cast<size_t>(i)]);
    if (!set.files.empty()) out.files.push_back(set.files[static_cast<size_t>(i)]);
  }
  return out;
}

/// The run's dataset folder, checked to be there.
fs::path DatasetOf(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir)) throw RunFolderError(run_dir.string() + ": no such run folder");
  const fs::path dataset = run_dir / records::kDatasetDir;
  if (!fs::is_directory(dataset)) {
    throw RunFolderError(dataset.string() + ": missing (the run was made with --no-render); render it with "
                         "uavsim render " + run_dir.string());
  }
  return dataset;
}

ImageSet ReadTestSet(const fs::path& dataset, int size) {
  ImageSet test = ReadSet(dataset / "test", size);
  if (test.count() == 0) {
    throw RunFolderError((dataset / "test").string() + ": no held-out frames; render with --test-frames N, N > 0");
  }
  return test;
}

}  // namespace

double AccuracySpreadPoints(const std::vector<double>& accuracies) {
  if (accuracies.size() < 2) return 0.0;
  const double n = static_cast<double>(accuracies.size());
  const double mean = std::accumulate(accuracies.begin(), accuracies.end(), 0.0) / n;
  double var = 0.0;
  for (double a : accuracies) var += (100.0 * (a - mean)) * (100.0 * (a - mean));
  return std::sqrt(var / n);
}

TrainingReport TrainRunFolder(const fs::path& run_dir, const TrainingOptions& options, const TowerProgress& progress) {
  if (!fs::is_directory(run_dir)) throw RunFolderError(run_dir.string() + ": no such run folder");
  const int towers = TowerCount(run_dir);
  const fs::path dataset = DatasetOf(run_dir);
  const auto start = std::chrono::steady_clock::now();
  const ImageSet test = ReadTestSet(dataset, options.input_size);
  TrainingReport report;
  report.options = options;
  report.test_frames = static_cast<int>(test.count());
  std::vector<double> accuracies, losses;
  for (int i = 0; i < towers; ++i) {
    TowerTraining t;
    t.tower = i;
    const fs::path folder = dataset / ("tower_" + std::to_string(i));
    // A tower that received nothing has no folder: reported as untrained, not an error.
    const ImageSet train = fs::is_directory(folder) ? ReadSet(folder, options.input_size) : ImageSet{};
    t.frames = static_cast<int>(train.count());
    t.class_frames = train.per_class();
    if (t.frames > 0) {
      t.result = TrainClassifier(train, test, options,
                                 [&](int epoch, std::int64_t done, std::int64_t total, const EpochStats& running) {
                                   if (progress) progress(i, towers, epoch, done, total, running);
                                 });
      t.trained = true;
      accuracies.push_back(t.result.test_accuracy);
      losses.push_back(t.result.test_loss);
    }
    report.towers.push_back(std::move(t));
  }
  if (!accuracies.empty()) {
    const double n = static_cast<double>(accuracies.size());
    report.total_accuracy = std::accumulate(accuracies.begin(), accuracies.end(), 0.0) / n;
    report.total_loss = std::accumulate(losses.begin(), losses.end(), 0.0) / n;
    report.accuracy_std = AccuracySpreadPoints(accuracies);
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string TrainingJson(const TrainingReport& report) {
  ordered_json j = OptionsJson(report.options);
  j["test_frames"] = report.test_frames;
  ordered_json towers = ordered_json::array();
  for (const TowerTraining& t : report.towers) {
    ordered_json loss = ordered_json::array(), accuracy = ordered_json::array();
    for (const EpochStats& e : t.result.epochs) {
      loss.push_back(e.loss);
      accuracy.push_back(e.accuracy);
    }
    ordered_json classes;
    for (size_t c = 0; c < kClassNames.size(); ++c) classes[std::string(kClassNames[c])] = t.class_frames[c];
    towers.push_back({{"tower", t.tower},
                      {"frames", t.frames},
                      {"class_frames", classes},
                      {"trained", t.trained},
                      {"train_loss", loss},
                      {"train_accuracy", accuracy},
                      {"test_accuracy", t.trained ? NumberOrNull(t.result.test_accuracy) : ordered_json(nullptr)},
                      {"test_loss", t.trained ? NumberOrNull(t.result.test_loss) : ordered_json(nullptr)},
                      {"test_confusion", t.trained ? ordered_json(t.result.test_confusion) : ordered_json(nullptr)},
                      {"train_s", t.result.train_s}});
  }
  j["towers"] = towers;
  const bool any = std::any_of(report.towers.begin(), report.towers.end(), [](const TowerTraining& t) { return t.trained; });
  j["total_accuracy"] = any ? ordered_json(report.total_accuracy) : ordered_json(nullptr);
  j["accuracy_std"] = any ? ordered_json(report.accuracy_std) : ordered_json(nullptr);
  j["total_loss"] = any ? ordered_json(report.total_loss) : ordered_json(nullptr);
  j["wall_s"] = report.wall_s;
  return j.dump(2) + "\n";
}

std::string TrainingTable(const TrainingReport& report) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "training results (%s, %d epochs, batch %d, test set %d frames)\n",
                report.options.model.c_str(), report.options.epochs, report.options.batch, report.test_frames);
  out += line;
  out += "  tower       frames  accuracy    loss\n";
  for (const TowerTraining& t : report.towers) {
    if (t.trained) {
      std::snprintf(line, sizeof line, "  Tower #%-3d %7d   %5.1f %%  %6.3f\n", t.tower + 1, t.frames,
                    100.0 * t.result.test_accuracy, t.result.test_loss);
    } else {
      std::snprintf(line, sizeof line, "  Tower #%-3d %7d   no frames, not trained\n", t.tower + 1, t.frames);
    }
    out += line;
  }
  std::snprintf(line, sizeof line, "  Total Accuracy        %5.1f %%\n  Standard Deviation    %6.3f\n  Total Loss           %7.3f\n",
                100.0 * report.total_accuracy, report.accuracy_std, report.total_loss);
  out += line;
  return out;
}

std::vector<CurvePoint> LearningCurve(const ImageSet& pool, const ImageSet& test, const std::vector<int>& sizes,
                                      const TrainingOptions& options, const BatchProgress& progress) {
  std::vector<std::int64_t> order(static_cast<size_t>(pool.count()));
  std::iota(order.begin(), order.end(), 0);
  world::Rng rng(options.seed, 1);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);  // Fisher-Yates
  std::vector<CurvePoint> points;
  for (int n : sizes) {
    if (n < 1 || n > pool.count()) {
      throw std::invalid_argument("learning-curve size " + std::to_string(n) + ": expected 1 to " +
                                  std::to_string(pool.count()) + " (the frames in the pool)");
    }
    const ImageSet train = Subset(pool, std::vector<std::int64_t>(order.begin(), order.begin() + n));
    const TrainResult r = TrainClassifier(train, test, options, progress);
    points.push_back({n, r.test_accuracy, r.test_loss});
  }
  return points;
}

std::vector<CurvePoint> RunLearningCurve(const fs::path& run_dir, const std::vector<fs::path>& pools,
                                         const std::vector<int>& sizes, const TrainingOptions& options,
                                         int* test_frames, const BatchProgress& progress) {
  const fs::path dataset = DatasetOf(run_dir);
  const ImageSet test = ReadTestSet(dataset, options.input_size);
  ImageSet pool;
  if (!pools.empty()) {
    for (const fs::path& root : pools) pool.Append(ReadSet(root, options.input_size));
  } else {
    std::vector<fs::path> roots;
    for (const fs::directory_entry& e : fs::directory_iterator(dataset)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && (name.rfind("tower_", 0) == 0 || name == "undelivered")) roots.push_back(e.path());
    }
    std::sort(roots.begin(), roots.end());
    for (const fs::path& root : roots) pool.Append(ReadSet(root, options.input_size));
  }
  if (test_frames) *test_frames = static_cast<int>(test.count());
  return LearningCurve(pool, test, sizes, options, progress);
}

std::string LearningCurveJson(const std::vector<CurvePoint>& points, const TrainingOptions& options, int test_frames) {
  ordered_json j = OptionsJson(options);
  j["test_frames"] = test_frames;
  ordered_json list = ordered_json::array();
  for (const CurvePoint& p : points) {
    list.push_back({{"frames", p.frames}, {"test_accuracy", p.test_accuracy}, {"test_loss", p.test_loss}});
  }
  j["points"] = list;
  return j.dump(2) + "\n";
}

}  // namespace uavsim::learning
