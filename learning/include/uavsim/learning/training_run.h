// Training every tower of a run folder (`uavsim train`): each tower's classifier learns from the
// frames delivered to it (dataset/tower_<i>/) and is judged on the run's held-out dataset/test/.
// Also the learning curve: test accuracy against the number of training frames.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/learning/classifier.h"
#include "uavsim/records/run_folder.h"

namespace uavsim::learning {

/// A run folder that cannot be trained (missing, without its summary or without a dataset) is a
/// records::RunFolderError.
using records::RunFolderError;

struct TowerTraining {
  int tower = 0;
  int frames = 0;
  std::array<int, 3> class_frames{};  ///< by kClassNames
  bool trained = false;               ///< false for a tower that received no frames
  TrainResult result;                 ///< empty when not trained
};

struct TrainingReport {
  TrainingOptions options;
  int test_frames = 0;
  std::vector<TowerTraining> towers;
  double total_accuracy = 0.0;  ///< mean test accuracy of the trained towers
  double accuracy_std = 0.0;    ///< population standard deviation of those, in percentage points
  double total_loss = 0.0;      ///< mean test loss of the trained towers
  double wall_s = 0.0;
};

/// Called after every batch: the tower being trained (index into the report's towers), how many
/// towers, and the classifier's own progress.
using TowerProgress = std::function<void(int tower, int towers, int epoch, std::int64_t done, std::int64_t total,
                                         const EpochStats& running)>;

/// The population standard deviation of test accuracies (fractions), in percentage points: the
/// paper's "Standard Deviation" row. 0 for fewer than two.
double AccuracySpreadPoints(const std::vector<double>& accuracies);

/// Trains every tower of `run_dir`; the number of towers comes from summary.json. Throws
/// RunFolderError on a folder that is not a rendered run.
TrainingReport TrainRunFolder(const std::filesystem::path& run_dir, const TrainingOptions& options,
                              const TowerProgress& progress = {});

/// training.json: the options, then per tower under `towers` its frames, per-epoch train_loss and
/// train_accuracy, and test_accuracy and test_loss (null for a tower not trained).
std::string TrainingJson(const TrainingReport& report);

/// The table of the paper's "Training results": accuracy and loss per tower, total accuracy,
/// standard deviation and total loss.
std::string TrainingTable(const TrainingReport& report);

struct CurvePoint {
  int frames = 0;
  double test_accuracy = 0.0;
  double test_loss = 0.0;
};

/// Trains on nested random subsets of `pool` (the first n of one seeded shuffle, for each n of
/// `sizes`) and judges each on `test`. Throws std::invalid_argument if a size exceeds the pool.
std::vector<CurvePoint> LearningCurve(const ImageSet& pool, const ImageSet& test, const std::vector<int>& sizes,
                                      const TrainingOptions& options, const BatchProgress& progress = {});

/// The learning curve of a run: a pool of training frames (every ImageFolder root of `pools`, or,
/// if none is given, every frame of the run's dataset but its test set) against the run's test set.
/// Throws RunFolderError on a folder that is not a rendered run, std::invalid_argument on a size
/// larger than the pool.
std::vector<CurvePoint> RunLearningCurve(const std::filesystem::path& run_dir,
                                         const std::vector<std::filesystem::path>& pools,
                                         const std::vector<int>& sizes, const TrainingOptions& options,
                                         int* test_frames, const BatchProgress& progress = {});

/// learning_curve.json: the options and one {frames, test_accuracy, test_loss} a point.
std::string LearningCurveJson(const std::vector<CurvePoint>& points, const TrainingOptions& options, int test_frames);

}  // namespace uavsim::learning
