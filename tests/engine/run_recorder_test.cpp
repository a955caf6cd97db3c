// RunToFolder's recorders (engine/run.h): what the videos and any other recorder of a run rely on.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/files.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"

namespace uavsim::engine {
namespace {

/// Notes every tick it is shown and what the run folder held when it was told to finish.
class TickLog : public RunRecorder {
 public:
  explicit TickLog(std::string name) : name_(std::move(name)) {}

  void Observe(const Simulation& sim) override { ticks.push_back(sim.tick()); }
  SummaryEntries Finish(const Simulation& sim, const std::filesystem::path& out_dir) override {
    ++finished;
    finish_tick = sim.tick();
    telemetry_there = std::filesystem::is_regular_file(out_dir / records::kTelemetryCsv);
    decisions_there = std::filesystem::is_regular_file(out_dir / records::kDecisionsCsv);
    marked_by = records::IncompleteBy(out_dir).value_or("");
    return {{name_ + "_ticks", static_cast<std::int64_t>(ticks.size())},
            {name_ + "_last", ticks.back()}};
  }

  std::vector<std::int64_t> ticks;
  int finished = 0;
  std::int64_t finish_tick = -1;
  bool telemetry_there = false;
  bool decisions_there = false;
  std::string marked_by;  ///< the folder's INCOMPLETE marker while its files are written

 private:
  std::string name_;
};

TEST(RunRecorder, SeesTheStartAndEveryTickThenFinishesOnceAfterTheRecords) {
  const Scenario s = LoadPaperScenario();
  testing::ScratchDir dir("run_recorder");
  TickLog log("log");
  const double duration_s = 2.0;
  RunToFolder(s, {dir.path(), duration_s, false, {&log}});

  const std::int64_t end_tick = static_cast<std::int64_t>(duration_s * s.simulation.physics_hz);
  ASSERT_EQ(log.ticks.size(), static_cast<std::size_t>(end_tick + 1));
  for (std::size_t k = 0; k < log.ticks.size(); ++k)
    EXPECT_EQ(log.ticks[k], static_cast<std::int64_t>(k));
  EXPECT_EQ(log.finished, 1);
  EXPECT_EQ(log.finish_tick, end_tick);
  EXPECT_TRUE(log.telemetry_there);
  EXPECT_TRUE(log.decisions_there);
  // Marked incomplete while the files are written, and no longer once the run is written.
  EXPECT_EQ(log.marked_by, "run");
  EXPECT_EQ(records::IncompleteBy(dir.path()), std::nullopt);
}

TEST(RunRecorder, ItsEntriesCloseTheSummaryInTheOrderTheRecordersWereGiven) {
  const Scenario s = LoadPaperScenario();
  testing::ScratchDir dir("run_recorder_summary");
  TickLog first("first");
  TickLog second("second");
  RunToFolder(s, {dir.path(), 1.0, false, {&first, &second}});

  const auto summary =
      nlohmann::ordered_json::parse(testing::ReadFile(dir / records::kSummaryJson));
  std::vector<std::string> keys;
  for (const auto& item : summary.items()) keys.push_back(item.key());
  ASSERT_GE(keys.size(), 4u);
  const std::vector<std::string> last(keys.end() - 4, keys.end());
  EXPECT_EQ(last,
            (std::vector<std::string>{"first_ticks", "first_last", "second_ticks", "second_last"}));
  EXPECT_EQ(summary.at("first_ticks").get<std::int64_t>(),
            static_cast<std::int64_t>(first.ticks.size()));
  EXPECT_EQ(summary.at("second_last").get<std::int64_t>(), second.ticks.back());
}

TEST(RunRecorder, ARunWithoutRecordersWritesTheSameRecordsAsOneWithThem) {
  const Scenario s = LoadPaperScenario();
  testing::ScratchDir dir("run_recorder_same");
  TickLog log("log");
  RunToFolder(s, {dir / "plain", 2.0});
  RunToFolder(s, {dir / "recorded", 2.0, false, {&log}});
  for (const char* file :
       {records::kTelemetryCsv, records::kTowersCsv, records::kEventsCsv, records::kContentsCsv}) {
    const std::string plain = testing::ReadFile(dir / "plain" / file);
    ASSERT_FALSE(plain.empty()) << file << " is missing";  // two missing files would compare equal
    EXPECT_EQ(plain, testing::ReadFile(dir / "recorded" / file)) << file;
  }
}

}  // namespace
}  // namespace uavsim::engine
