// The run folder's readers on rows written under the headers `uavsim run` writes: values read
// back by column name, and a malformed row named by file and line.
#include "uavsim/records/run_folder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/files.h"

namespace uavsim::records {
namespace {

namespace fs = std::filesystem;
using world::RegionState;

TEST(RunFolder, CsvFilesWrittenUnderTheirHeadersAreReadBackAndBadRowsNamed) {
  // Rows as `uavsim run` writes them, under the headers it writes.
  const uavsim::testing::ScratchDir scratch("run_folder");
  const fs::path root = scratch.path();
  const fs::path contents = root / kContentsCsv;
  {
    std::ofstream out(contents);
    out << kContentsHeader << "\n"
        << "0,1,2,fire,12.500,3,1.000,2.000,50.000,1.000000000,0.000000000,0.000000000,0.000000000,0,30.000\n"
        << "1,0,4,smoke,13.000,2,5.000,6.000,40.000,1.000000000,0.000000000,0.000000000,0.000000000,-1,-1.000\n";
  }
  const auto caps = ReadCaptures(contents);
  ASSERT_EQ(caps.size(), 2u);
  EXPECT_EQ(caps[0].region, 2);
  EXPECT_EQ(caps[0].state, RegionState::kFire);
  EXPECT_EQ(caps[0].frames, 3);
  EXPECT_DOUBLE_EQ(caps[0].p_W.z(), 50.0);
  EXPECT_EQ(caps[1].tower, -1);
  {
    std::ofstream out(contents, std::ios::app);
    out << "2,0,4,smoke,abc,2,5.000,6.000,40.000,1,0,0,0,-1,-1.000\n";
  }
  try {
    ReadCaptures(contents);
    FAIL() << "a malformed row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("contents.csv:4"), std::string::npos) << e.what();
  }

  const fs::path events = root / kEventsCsv;
  {
    std::ofstream out(events);
    out << kEventsHeader << "\n"
        << "1,0.000,0,1.0,1.0,default\n1,0.000,1,2.0,1.0,fire\n"
        << "2,100.000,0,1.0,1.0,smoke\n2,100.000,1,2.0,1.0,fire\n";
  }
  const auto h = ReadRegionHistory(events);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0], (std::vector<RegionState>{RegionState::kDefault, RegionState::kFire}));
  EXPECT_EQ(h[1], (std::vector<RegionState>{RegionState::kSmoke, RegionState::kFire}));
  {
    std::ofstream out(events, std::ios::app);
    out << "3,200.000,0,1.0,1.0,burning\n";
  }
  try {
    ReadRegionHistory(events);
    FAIL() << "a malformed row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("events.csv:6"), std::string::npos) << e.what();
  }

  const fs::path telemetry = root / kTelemetryCsv;
  {
    std::ofstream out(telemetry);
    out << kTelemetryHeader << "\n"
        << "0.000,0,1.000,2.000,100.000,0,0,0,0,12,130,367697,1.000000,survey,17.400,7.471\n"
        << "0.000,1,5.000,6.000,98.000,0,0,0,0,12,130,367697,1.000000,transit,17.400,7.471\n"
        << "1.000,0,1.500,2.000,100.000,0,0,0,0,12,130,367500,0.999000,survey,17.400,7.471\n"
        << "1.000,1,5.000,6.000,0.100,0,0,0,0,0,0,0,0.000000,dead,17.400,7.471\n";
  }
  const FleetTrack track = ReadFleetTrack(telemetry);
  ASSERT_EQ(track.uavs.size(), 2u);
  ASSERT_EQ(track.uavs[0].size(), 2u);
  EXPECT_DOUBLE_EQ(track.uavs[0][1].t_s, 1.0);
  EXPECT_DOUBLE_EQ(track.uavs[0][1].p_W.x(), 1.5);
  EXPECT_FALSE(track.uavs[1][0].dead);
  EXPECT_TRUE(track.uavs[1][1].dead);
  {
    std::ofstream out(telemetry, std::ios::app);
    out << "0.500,1,5.000,6.000,0.100,0,0,0,0,0,0,0,0.000000,dead,17.400,7.471\n";
  }
  try {
    ReadFleetTrack(telemetry);
    FAIL() << "rows out of time order were read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("telemetry.csv:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time order"), std::string::npos) << e.what();
  }
}

/// The message of the RunFolderError `read` throws, or "" if it throws none.
template <typename Read>
std::string RunFolderErrorOf(Read read) {
  try {
    read();
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "";
}

TEST(RunFolder, AHeaderThatNamesAColumnTwiceIsRefused) {
  // Found by fuzzing (fuzz/regressions/run_records/): a name given twice left fewer columns than
  // fields, and a row of the columns' count was read past its end.
  const uavsim::testing::ScratchDir scratch("run_folder_twice");
  const fs::path telemetry = scratch / "telemetry.csv";
  std::ofstream(telemetry) << "t_s,uav,x_m,y_m,z_m,mode,t_s\n0.000,0,1.0,2.0,3.0,survey\n";
  try {
    ReadFleetTrack(telemetry);
    FAIL() << "a header naming t_s twice was read";
  } catch (const RunFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("telemetry.csv:1: column 't_s' given twice"), std::string::npos) << e.what();
  }
}

TEST(RunFolder, TheFleetsEnergyIsTheMeanLowestAndHighestAtEachTime) {
  const uavsim::testing::ScratchDir scratch("fleet_energy");
  const fs::path telemetry = scratch.path() / kTelemetryCsv;
  // Two UAVs of one 360 kJ battery: energy_j = soc * 360000 where each is fullest.
  const auto write = [&](const std::string& extra) {
    std::ofstream out(telemetry);
    out << kTelemetryHeader << "\n"
        << "0.000,0,0,0,0,0,0,0,0,0,0,360000.000,1.000000,survey,17.400,7.471\n"
        << "0.000,1,0,0,0,0,0,0,0,0,0,324000.000,0.900000,survey,17.400,7.471\n"
        << "1.000,0,0,0,0,0,0,0,0,0,0,300000.000,0.833333,survey,17.400,7.471\n"
        << "1.000,1,0,0,0,0,0,0,0,0,0,100000.000,0.277778,survey,17.400,7.471\n"
        << extra;
  };
  write("");
  const FleetEnergy energy = ReadFleetEnergy(telemetry);
  EXPECT_EQ(energy.uavs, 2);
  EXPECT_EQ(energy.t_s, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(energy.mean_j, (std::vector<double>{342000.0, 200000.0}));
  EXPECT_EQ(energy.min_j, (std::vector<double>{324000.0, 100000.0}));
  EXPECT_EQ(energy.max_j, (std::vector<double>{360000.0, 300000.0}));
  ASSERT_TRUE(energy.capacity_j.has_value());
  EXPECT_EQ(*energy.capacity_j, 360000.0);

  // Batteries 1 % apart (UAV 1 at 91 % of 363.6 kJ) share no size.
  write("2.000,1,0,0,0,0,0,0,0,0,0,330876.000,0.910000,survey,17.400,7.471\n"
        "2.000,0,0,0,0,0,0,0,0,0,0,250000.000,0.700000,survey,17.400,7.471\n");
  EXPECT_FALSE(ReadFleetEnergy(telemetry).capacity_j.has_value());

  write("2.000,1,0,0,0,0,0,0,0,0,0,1.000,0.100000,survey,17.400,7.471\n");
  EXPECT_NE(RunFolderErrorOf([&] { ReadFleetEnergy(telemetry); }).find("no row for UAV 0 at t_s=2"),
            std::string::npos);
  write("1.000,1,0,0,0,0,0,0,0,0,0,1.000,0.100000,survey,17.400,7.471\n");
  EXPECT_NE(RunFolderErrorOf([&] { ReadFleetEnergy(telemetry); })
                .find("telemetry.csv:6: a second row for UAV 1 at t_s=1"),
            std::string::npos);
}

TEST(RunFolder, TowerFramesAreEveryTowersSeriesAndATowerOutOfRangeIsNamed) {
  const uavsim::testing::ScratchDir scratch("tower_frames");
  const fs::path towers = scratch.path() / kTowersCsv;
  const auto write = [&](const std::string& extra) {
    std::ofstream out(towers);
    out << kTowersHeader << "\n0.000,0,0,0,0\n0.000,1,0,0,0\n30.000,0,4,1,0\n30.000,1,7,2,4\n" << extra;
  };
  write("");
  const TowerFrames frames = ReadTowerFrames(towers, 2);
  EXPECT_EQ(frames.t_s, (std::vector<double>{0.0, 30.0}));
  ASSERT_EQ(frames.frames.size(), 2u);
  EXPECT_EQ(frames.frames[0], (std::vector<double>{0.0, 4.0}));
  EXPECT_EQ(frames.frames[1], (std::vector<double>{0.0, 7.0}));
  // A tower with no rows at all is missing at every time.
  EXPECT_NE(RunFolderErrorOf([&] { ReadTowerFrames(towers, 3); }).find("no row for tower 2 at t_s=0"),
            std::string::npos);
  write("60.000,2,1,1,0\n");
  EXPECT_NE(RunFolderErrorOf([&] { ReadTowerFrames(towers, 2); })
                .find("towers.csv:6: tower 2, but the run has 2 towers"),
            std::string::npos);
}

TEST(RunFolder, RowsWrittenUnderTheirHeadersReadBackAndPrintAsTheFilesDo) {
  const uavsim::testing::ScratchDir scratch("write_rows");
  const auto write = [&](const char* name, const char* header, const auto& rows) {
    const fs::path path = scratch.path() / name;
    std::FILE* out = std::fopen(path.c_str(), "w");
    std::fprintf(out, "%s\n", header);
    rows(out);
    std::fclose(out);
    return path;
  };
  const fs::path telemetry = write(kTelemetryCsv, kTelemetryHeader, [](std::FILE* out) {
    WriteRow(out, TelemetryRow{0.0, 0, {1.0, 2.0, 100.0}, {3.0, 4.0, -0.0000004}, 13.5, 128.9, 360000.0, 1.0, "survey",
                               15.2, 8.4802631});
    WriteRow(out, TelemetryRow{1.0, 0, {1.5, 2.0, 100.0}, {0, 0, 0}, 13.5, 128.9, 324000.0, 0.9, "transit", 15.1, -0.0000004});
  });
  const std::string text = uavsim::testing::ReadFile(telemetry);
  // Speed is the velocity's norm; a tiny negative prints as 0.000, never -0.000.
  EXPECT_NE(text.find("0.000,0,1.000,2.000,100.000,3.000,4.000,0.000,5.000,13.500,128.900,360000.000,1.000000,survey,15.200,8.480\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(",transit,15.100,0.000\n"), std::string::npos) << text;
  const FleetTrack track = ReadFleetTrack(telemetry);
  ASSERT_EQ(track.uavs.size(), 1u);
  EXPECT_DOUBLE_EQ(track.uavs[0][1].p_W.x(), 1.5);
  EXPECT_EQ(ReadFleetEnergy(telemetry).max_j, (std::vector<double>{360000.0, 324000.0}));

  const fs::path towers = write(kTowersCsv, kTowersHeader, [](std::FILE* out) {
    WriteRow(out, TowerRow{0.0, 0, 0, 0});
    WriteRow(out, TowerRow{10.0, 0, 12, 3, 4});
  });
  EXPECT_EQ(ReadTowerFrames(towers, 1).frames[0], (std::vector<double>{0.0, 12.0}));

  const fs::path events = write(kEventsCsv, kEventsHeader, [](std::FILE* out) {
    WriteRow(out, EventRow{1, 0.0, 0, {62.5, 62.5}, RegionState::kDefault});
    WriteRow(out, EventRow{1, 0.0, 1, {187.5, 62.5}, RegionState::kFire});
  });
  EXPECT_EQ(ReadRegionHistory(events), (std::vector<std::vector<RegionState>>{{RegionState::kDefault, RegionState::kFire}}));

  Capture content{7, 2, 1, RegionState::kSmoke, 12.5, 4, {10.0, 20.0, 99.9996}, Eigen::Quaterniond::Identity(), 3};
  const fs::path contents = write(kContentsCsv, kContentsHeader, [&](std::FILE* out) { WriteRow(out, content, 30.0); });
  const std::vector<Capture> back = ReadCaptures(contents);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].content, 7);
  EXPECT_EQ(back[0].state, RegionState::kSmoke);
  EXPECT_EQ(back[0].tower, 3);
  EXPECT_DOUBLE_EQ(back[0].p_W.z(), 100.0);  // to the millimetre

  const fs::path decisions = write(kDecisionsCsv, kDecisionsHeader, [](std::FILE* out) {
    WriteRow(out, DecisionRow{1, 0.0, 4, 2, 0.5, 0.25, 0.75, "exact", 12, 0.0, 0.001});
    WriteRow(out, DecisionRow{2, 600.0, 4, -1, 0.5, 0.25, 0.75, "greedy", 0, std::nan(""), 0.001});
  });
  // A policy that proves no bound leaves the gap empty.
  EXPECT_NE(uavsim::testing::ReadFile(decisions).find("2,600.000,4,-1,0.500000000,0.250000000,0.750000000,greedy,0,,0.001000\n"),
            std::string::npos);
}

}  // namespace
}  // namespace uavsim::records
