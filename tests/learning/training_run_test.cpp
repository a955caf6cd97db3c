// Training a run folder: every tower of summary.json reported, a tower without frames reported as
// such, training.json and the table in the paper's shape, and clear errors for folders that are
// not rendered runs.
#include "uavsim/learning/training_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/files.h"
#include "uavsim/render/image.h"

namespace uavsim::learning {
namespace {

namespace fs = std::filesystem;

/// A plain image of one colour per class, so that a tiny model separates them.
void WriteImages(const fs::path& folder, int label, int count) {
  static constexpr std::uint8_t kColours[3][3] = {{60, 120, 60}, {240, 120, 20}, {200, 200, 200}};
  fs::create_directories(folder);
  for (int n = 0; n < count; ++n) {
    render::RgbImage image{16, 16, std::vector<std::uint8_t>(16 * 16 * 3)};
    for (size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = static_cast<std::uint8_t>(kColours[label][i % 3] + (i * 7 + n) % 11);
    render::WritePng(folder / ("f" + std::to_string(n) + ".png"), image);
  }
}

/// A run folder of two towers, the second with no frames at all.
void MakeRun(const fs::path& run) {
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << R"({"tower_frames": [12, 0]})";
  for (int label = 0; label < 3; ++label) {
    WriteImages(run / "dataset" / "tower_0" / std::string(kClassNames[label]), label, 4);
    WriteImages(run / "dataset" / "undelivered" / std::string(kClassNames[label]), label, 2);
    WriteImages(run / "dataset" / "test" / std::string(kClassNames[label]), label, 3);
  }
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

TEST(TrainingRunTest, LearningCurveUsesNestedSubsetsOfThePool) {
  const testing::ScratchDir dir("learning_curve");
  MakeRun(dir / "run");
  int test_frames = 0;
  TrainingOptions o = Small();
  o.epochs = 2;
  const std::vector<CurvePoint> points = RunLearningCurve(dir / "run", {}, {3, 18}, o, &test_frames);
  ASSERT_EQ(points.size(), 2u);  // the pool: 12 delivered + 6 undelivered frames
  EXPECT_EQ(points[0].frames, 3);
  EXPECT_EQ(points[1].frames, 18);
  EXPECT_EQ(test_frames, 9);
  EXPECT_THROW(RunLearningCurve(dir / "run", {}, {19}, o, &test_frames), std::invalid_argument);
  const nlohmann::json j = nlohmann::json::parse(LearningCurveJson(points, o, test_frames));
  EXPECT_EQ(j["points"][1]["frames"], 18);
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
