// Training a run folder: every tower of summary.json reported, a tower without frames reported as
// such, training.json and the table in the paper's shape, and clear errors for folders that are
// not rendered runs.
#include "uavsim/learning/training_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/files.h"
#include "uavsim/render/image.h"

namespace uavsim::learning {
namespace {

namespace fs = std::filesystem;

/// Images `first` to `first + count - 1` of a class: a plain colour per class, so that a tiny model
/// separates them, with a faint pattern that differs from image to image (up to 11 of them).
void WriteImages(const fs::path& folder, int label, int first, int count) {
  static constexpr std::uint8_t kColours[3][3] = {{60, 120, 60}, {240, 120, 20}, {200, 200, 200}};
  fs::create_directories(folder);
  for (int n = first; n < first + count; ++n) {
    render::RgbImage image{16, 16, std::vector<std::uint8_t>(16 * 16 * 3)};
    for (size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = static_cast<std::uint8_t>(kColours[label][i % 3] + (i * 7 + n) % 11);
    render::WritePng(folder / ("f" + std::to_string(n) + ".png"), image);
  }
}

/// A run folder of two towers, the second with no frames at all; no two frames are the same.
void MakeRun(const fs::path& run) {
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << R"({"tower_frames": [12, 0]})";
  for (int label = 0; label < 3; ++label) {
    WriteImages(run / "dataset" / "tower_0" / std::string(kClassNames[label]), label, 0, 4);
    WriteImages(run / "dataset" / "undelivered" / std::string(kClassNames[label]), label, 4, 2);
    WriteImages(run / "dataset" / "test" / std::string(kClassNames[label]), label, 6, 3);
  }
}

/// Image `i` of `set` alone.
ImageSet Image(const ImageSet& set, std::int64_t i) {
  const std::ptrdiff_t bytes = 3 * static_cast<std::ptrdiff_t>(set.size) * set.size;
  ImageSet one;
  one.size = set.size;
  one.pixels.assign(set.pixels.begin() + i * bytes, set.pixels.begin() + (i + 1) * bytes);
  one.labels = {set.labels[static_cast<size_t>(i)]};
  return one;
}

TrainingOptions Small() {
  TrainingOptions o;
  o.input_size = 16;
  o.width = 0.5;
  o.epochs = 8;
  o.batch = 4;
  o.threads = 1;
  return o;
}

TEST(TrainingRunTest, ReportsEveryTowerAndOneWithoutFrames) {
  const testing::ScratchDir dir("training_run");
  MakeRun(dir / "run");
  const TrainingReport report = TrainRunFolder(dir / "run", Small());
  ASSERT_EQ(report.towers.size(), 2u);
  EXPECT_TRUE(report.towers[0].trained);
  EXPECT_EQ(report.towers[0].frames, 12);
  EXPECT_EQ(report.towers[0].class_frames, (std::array<int, 3>{4, 4, 4}));
  EXPECT_EQ(report.towers[0].result.epochs.size(), 8u);
  EXPECT_FALSE(report.towers[1].trained);
  EXPECT_EQ(report.towers[1].frames, 0);
  EXPECT_EQ(report.test_frames, 9);
  // One trained tower: the totals are its own figures and there is no spread.
  EXPECT_EQ(report.total_accuracy, report.towers[0].result.test_accuracy);
  EXPECT_EQ(report.accuracy_std, 0.0);

  const nlohmann::json j = nlohmann::json::parse(TrainingJson(report));
  ASSERT_EQ(j.at("towers").size(), 2u);
  EXPECT_EQ(j["towers"][0]["train_loss"].size(), 8u);
  EXPECT_EQ(j["towers"][0]["test_accuracy"].get<double>(), report.towers[0].result.test_accuracy);
  EXPECT_TRUE(j["towers"][1]["test_accuracy"].is_null());
  EXPECT_EQ(j["towers"][1]["frames"], 0);
  EXPECT_EQ(j["batch"], 4);
  EXPECT_EQ(j["lr_schedule"], "cosine");

  const std::string table = TrainingTable(report);
  EXPECT_NE(table.find("no frames, not trained"), std::string::npos) << table;
  EXPECT_NE(table.find("Standard Deviation"), std::string::npos) << table;
}

TEST(TrainingRunTest, TheSpreadIsThePopulationDeviationInPoints) {
  // The paper's ResNet50 column: towers at 96.4, 96.3, 96.0, 96.3 and 96.8 % give 0.258.
  EXPECT_NEAR(AccuracySpreadPoints({0.964, 0.963, 0.960, 0.963, 0.968}), 0.258, 5e-4);  // its printed digits
  EXPECT_EQ(AccuracySpreadPoints({0.9}), 0.0);
  EXPECT_EQ(AccuracySpreadPoints({}), 0.0);
}

// Losses are float32: a frame's loss in two trainings may differ in its last bit (about 1e-7 of a
// loss near 1; measured: 0 to 2e-15). Distinct frames' losses must lie further apart than that to
// be told apart (measured: 5e-3 at the least).
constexpr double kLossMatch = 1e-6;
constexpr double kLossGap = 1e-4;

TEST(TrainingRunTest, LearningCurveUsesNestedSubsetsOfThePool) {
  const testing::ScratchDir dir("learning_curve");
  MakeRun(dir / "run");
  // Frozen weights: Adam's steps are at most lr in size, and a step of 1e-30 is lost in a float32
  // weight (one that starts at 0 moves by 1e-30, far below what a loss shows). With batches of one
  // image (batch norm in training mode normalises it by its own statistics) and no augmentation,
  // a batch's loss is then a function of its frame alone, the same in every training: the losses
  // of a curve point's batches name the frames it trained on. Every training starts from the
  // seed's weights (docs/learning.md, Determinism).
  TrainingOptions o = Small();
  o.epochs = 1;
  o.batch = 1;
  o.augment = false;
  o.lr = 1e-30;
  o.lr_schedule = "constant";
  // The pool as --curve reads it: every dataset folder but test/, tower_0 then undelivered.
  ImageSet pool = ReadImageFolder(dir / "run" / "dataset" / "tower_0", 16);
  pool.Append(ReadImageFolder(dir / "run" / "dataset" / "undelivered", 16));
  ASSERT_EQ(pool.count(), 18);
  std::vector<double> own;  // each pool frame's loss
  for (std::int64_t i = 0; i < pool.count(); ++i) {
    double loss = std::nan("");
    TrainClassifier(Image(pool, i), ImageSet{}, o,
                    [&](int, std::int64_t, std::int64_t, const EpochStats& s) { loss = s.loss; });
    own.push_back(loss);
  }
  std::vector<double> sorted = own;
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 1; k < sorted.size(); ++k) ASSERT_GT(sorted[k] - sorted[k - 1], kLossGap);

  std::vector<std::set<std::int64_t>> trained;  // per curve point, the pool frames of its batches
  double sum_before = 0.0;
  const BatchProgress progress = [&](int, std::int64_t done, std::int64_t,
                                     const EpochStats& running) {
    if (done == 1) {
      trained.emplace_back();
      sum_before = 0.0;
    }
    const double loss = running.loss * static_cast<double>(done) - sum_before;  // this batch's
    sum_before += loss;
    const auto nearest = std::min_element(own.begin(), own.end(), [&](double a, double b) {
      return std::abs(a - loss) < std::abs(b - loss);
    });
    EXPECT_NEAR(*nearest, loss, kLossMatch) << "a frame from outside the pool";
    EXPECT_TRUE(trained.back().insert(nearest - own.begin()).second) << "a frame trained on twice";
  };
  int test_frames = 0;
  const std::vector<CurvePoint> points =
      RunLearningCurve(dir / "run", {}, {3, 7, 18}, o, &test_frames, progress);
  ASSERT_EQ(points.size(), 3u);
  ASSERT_EQ(trained.size(), 3u);
  EXPECT_EQ(points[0].frames, 3);
  EXPECT_EQ(trained[0].size(), 3u);
  EXPECT_EQ(trained[1].size(), 7u);
  EXPECT_EQ(trained[2].size(), 18u);  // the whole pool, each frame once
  EXPECT_TRUE(
      std::includes(trained[1].begin(), trained[1].end(), trained[0].begin(), trained[0].end()));
  EXPECT_TRUE(
      std::includes(trained[2].begin(), trained[2].end(), trained[1].begin(), trained[1].end()));
  // A seeded shuffle's first frames, not the pool's (three of tower 0's defaults); seed 1's first
  // three are elsewhere, as any shuffle's are with probability 815 / 816.
  EXPECT_NE(trained[0], (std::set<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(test_frames, 9);
  EXPECT_THROW(RunLearningCurve(dir / "run", {}, {19}, o, &test_frames), std::invalid_argument);
  const nlohmann::json j = nlohmann::json::parse(LearningCurveJson(points, o, test_frames));
  ASSERT_EQ(j["points"].size(), 3u);
  EXPECT_EQ(j["points"][2]["frames"], 18);
  EXPECT_EQ(j["points"][2]["test_accuracy"].get<double>(), points[2].test_accuracy);
}

TEST(TrainingRunTest, FoldersThatAreNotRenderedRunsAreNamed) {
  const testing::ScratchDir dir("training_errors");
  const auto message = [&](const fs::path& run) {
    try {
      TrainRunFolder(run, Small());
    } catch (const RunFolderError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing").find("missing: no such run folder"), std::string::npos);
  fs::create_directories(dir / "empty");
  EXPECT_NE(message(dir / "empty").find("no summary.json"), std::string::npos) << message(dir / "empty");
  fs::create_directories(dir / "unrendered");
  std::ofstream(dir / "unrendered" / "summary.json") << R"({"tower_frames": [1]})";
  EXPECT_NE(message(dir / "unrendered").find("--no-render"), std::string::npos) << message(dir / "unrendered");
  fs::create_directories(dir / "broken" / "dataset" / "test");
  std::ofstream(dir / "broken" / "summary.json") << R"({"tower_fr)";
  EXPECT_NE(message(dir / "broken").find("incomplete or malformed"), std::string::npos) << message(dir / "broken");
}

}  // namespace
}  // namespace uavsim::learning
