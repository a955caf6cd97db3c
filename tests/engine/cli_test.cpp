// The `uavsim` program as a user runs it: bad input exits with status 2, says what was wrong and
// creates nothing; a short run writes exactly the run folder; `uavsim power` prints the model.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/files.h"
#include "support/program.h"
#include "uavsim/engine/run.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/engine/scenario_schema.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/scheduler/policy.h"

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

using testing::kBadInput;
using testing::Mentions;
using testing::Result;
using testing::ReadFile;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& csv_row) {
  std::vector<std::string> fields;
  std::istringstream in(csv_row);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

// Each test runs the program in a fresh, empty working directory of its own.
class CliTest : public testing::ProgramTest {};

// ---------------------------------------------------------------------------------------------
// Bad input: status 2, a message naming the problem, and no run folder.

struct BadInput {
  const char* name;
  const char* file;  // written to bad.toml when not null
  std::vector<std::string> args;
  std::vector<std::string> mentions;
};

// Names the case in test listings instead of dumping its bytes.
void PrintTo(const BadInput& c, std::ostream* out) {
  *out << c.name;
}

class CliBadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliBadInputTest, ExitsWithStatus2AndCreatesNothing) {
  const BadInput& c = GetParam();
  if (c.file) Write("bad.toml", c.file);
  std::vector<std::string> args = {"run"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  args.insert(args.end(), {"--out", "out", "--quiet"});
  const Result r = Uavsim(args);
  EXPECT_EQ(r.status, kBadInput) << r.output;
  for (const std::string& part : c.mentions) {
    EXPECT_TRUE(Mentions(r.output, part)) << "output does not mention \"" << part << "\":\n"
                                          << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "a run folder was created for bad input";
  EXPECT_FALSE(fs::exists(dir_ / "runs")) << "a default run folder was created for bad input";
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, CliBadInputTest,
    ::testing::Values(
        BadInput{"unknown_key",
                 "[fleet]\ncruise_speed_mps = 20.0\nbogus_key = 1\n",
                 {"bad.toml"},
                 {"uavsim: ", "bad.toml:3:", "unknown key", "'fleet.bogus_key'"}},
        BadInput{"unknown_table",
                 "[climate]\nwind_mps = 3\n",
                 {"bad.toml"},
                 {"bad.toml:1:", "unknown key", "'climate'"}},
        BadInput{
            "wrong_type",
            "[simulation]\nphysics_hz = 240.5\n",
            {"bad.toml"},
            {"bad.toml:2:", "'simulation.physics_hz'", "an integer", "a floating-point number"}},
        BadInput{"syntax_error",
                 "[fleet]\naltitude_m = 90.0\ncruise_speed_mps = = 3\n",
                 {"bad.toml"},
                 {"bad.toml:3:", "syntax error"}},
        BadInput{"out_of_range",
                 "\n[fleet]\ncruise_speed_mps = -3\n",
                 {"bad.toml"},
                 {"bad.toml:3:", "'fleet.cruise_speed_mps' = -3", "(0, 100]"}},
        BadInput{"missing_file",
                 nullptr,
                 {"no_such.toml"},
                 {"'no_such.toml' is neither a scenario file nor a built-in scenario",
                  "(paper, city, realistic)"}},
        BadInput{"set_unknown_key",
                 nullptr,
                 {"--set", "fleet.bogus_key=1"},
                 {"--set fleet.bogus_key=1", "unknown key", "'fleet.bogus_key'"}},
        BadInput{"set_without_equals",
                 nullptr,
                 {"--set", "fleet.altitude_m"},
                 {"--set fleet.altitude_m", "key=value"}},
        BadInput{"set_wrong_type",
                 nullptr,
                 {"--set", "fleet.altitude_m=high"},
                 {"--set fleet.altitude_m=high", "'fleet.altitude_m'", "a number", "a string"}},
        BadInput{"set_on_a_file",
                 "[fleet]\naltitude_m = 90.0\n",
                 {"bad.toml", "--set", "simulation.control_hz=50"},
                 {"--set simulation.control_hz=50", "240"}},
        BadInput{"negative_duration", nullptr, {"--duration", "-5"}, {"--duration", "'-5'", "> 0"}},
        BadInput{"zero_duration", nullptr, {"--duration", "0"}, {"--duration", "'0'", "> 0"}},
        BadInput{"text_duration", nullptr, {"--duration", "5s"}, {"--duration", "'5s'", "> 0"}},
        BadInput{"unknown_policy",
                 nullptr,
                 {"--policy", "greedy"},
                 {"--policy greedy", "allowed: none, proposed"}},
        BadInput{"epsilon_above_one",
                 nullptr,
                 {"--epsilon", "1.5"},
                 {"--epsilon 1.5", "'scheduler.epsilon' = 1.5", "[0, 1]"}},
        BadInput{"unknown_reward",
                 nullptr,
                 {"--reward", "fair"},
                 {"--reward fair", "allowed: normalized, paper"}},
        BadInput{"seed_beyond_int64",
                 nullptr,
                 {"--seed", "18446744073709551615"},
                 {"--seed 18446744073709551615", "[0, 9223372036854775807]"}},
        BadInput{"negative_seed", nullptr, {"--seed", "-1"}, {"--seed -1", "expected an integer"}},
        BadInput{"unknown_option", nullptr, {"--bogus-flag"}, {"--bogus-flag", "not expected"}},
        BadInput{"onboard_video_beyond_the_fleet",
                 nullptr,
                 {"--onboard-video", "10"},
                 {"--onboard-video 10", "no UAV 10", "allowed: 0 to 9"}},
        BadInput{"unknown_builtin_scenario",
                 nullptr,
                 {"town"},
                 {"'town'", "neither a scenario file nor a built-in scenario", "paper, city"}},
        BadInput{"table_with_a_generator",
                 "[fleet]\ntrajectory = \"random\"\nwaypoints_m = [[[1, 2]]]\n",
                 {"bad.toml"},
                 {"bad.toml:3:", "'fleet.waypoints_m'", "only read with fleet.trajectory = 'table'"}},
        BadInput{"onboard_video_beyond_the_city",
                 nullptr,
                 {"city", "--onboard-video", "1000"},
                 {"no UAV 1000 in a fleet of 1000", "allowed: 0 to 999"}},
        BadInput{"unknown_dataset_format",
                 nullptr,
                 {"--dataset-format", "imagefolder,voc"},
                 {"--dataset-format imagefolder,voc", "'voc'", "imagefolder, coco, yolo"}},
        BadInput{"onboard_video_of_a_uav_without_a_camera",
                 "[[sensors]]\nuavs = [0]\n",
                 {"bad.toml", "--onboard-video", "2"},
                 {"--onboard-video 2", "UAV 2 carries no camera"}},
        BadInput{"camera_of_a_uav_beyond_the_fleet",
                 "[[sensors]]\nuavs = [12]\n",
                 {"bad.toml"},
                 {"bad.toml:2:", "'sensors.uavs'", "0 to 9"}},
        BadInput{"onboard_video_negative",
                 nullptr,
                 {"--onboard-video", "-1", "--video"},
                 {"--onboard-video -1", "allowed: 0 to 9"}}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) {
      return std::string(param_info.param.name);
    });

// ---------------------------------------------------------------------------------------------
// Training and comparing.

TEST_F(CliTest, TrainNamesFoldersThatAreNotRenderedRuns) {
  const Result missing = Uavsim({"train", "nowhere"});
  EXPECT_EQ(missing.status, kBadInput) << missing.output;
  EXPECT_TRUE(Mentions(missing.output, "Directory does not exist: nowhere")) << missing.output;
  ASSERT_EQ(Uavsim({"run", "--duration", "5", "--out", "bare", "--quiet", "--no-render", "--no-report"}).status, 0);
  const Result bare = Uavsim({"train", "bare"});
  EXPECT_EQ(bare.status, kBadInput) << bare.output;
  EXPECT_TRUE(Mentions(bare.output, "--no-render")) << bare.output;
  EXPECT_FALSE(fs::exists(dir_ / "bare" / "training.json"));
  const Result model = Uavsim({"train", "bare", "--model", "alexnet"});
  EXPECT_EQ(model.status, kBadInput) << model.output;
  EXPECT_TRUE(Mentions(model.output, "allowed: cnn, resnet18, resnet50, vgg16")) << model.output;
}

TEST_F(CliTest, TrainWritesEveryTowerOfARenderedRun) {
  ASSERT_EQ(Uavsim({"run", "--duration", "700", "--out", "r", "--quiet", "--test-frames", "4", "--no-report"}).status, 0);
  const Result r = Uavsim({"train", "r", "--epochs", "2", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Mentions(r.output, "Total Accuracy")) << r.output;
  const nlohmann::json training = nlohmann::json::parse(ReadFile(dir_ / "r" / "training.json"));
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir_ / "r" / "summary.json"));
  ASSERT_EQ(summary.at("tower_frames").size(), 5u);
  ASSERT_EQ(training.at("towers").size(), 5u);
  EXPECT_EQ(training.at("test_frames"), 12);
  int trained = 0;
  for (const nlohmann::json& t : training["towers"]) {
    // Each tower trained on exactly the PNGs of its folder.
    int files = 0;
    const fs::path folder = dir_ / "r" / "dataset" / ("tower_" + std::to_string(t.at("tower").get<int>()));
    if (fs::exists(folder)) {
      for (const auto& e : fs::recursive_directory_iterator(folder)) files += e.path().extension() == ".png";
    }
    EXPECT_EQ(t.at("frames").get<int>(), files);
    EXPECT_EQ(t.at("trained").get<bool>(), files > 0);
    EXPECT_EQ(t.at("train_loss").size(), files > 0 ? 2u : 0u);
    trained += files > 0;
  }
  EXPECT_GT(trained, 0);  // 700 s: epoch 2's uploads have reached towers
}

TEST_F(CliTest, CompareIsASweepWhoseFindingsAreTheRunsOwnFigures) {
  const Result r = Uavsim({"compare", "--no-train", "--duration", "3600", "--seeds", "2", "--policies",
                           "proposed,comp1", "--out", "c", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path c = dir_ / "c";
  for (const char* file : {"report.html", "compare.json", "findings.json", "results.csv", "sweep.toml",
                           "runs/proposed-s1/summary.json", "runs/comp1-s2/summary.json"}) {
    EXPECT_TRUE(fs::exists(c / file)) << file;
  }
  int pngs = 0, svgs = 0;
  for (const auto& e : fs::directory_iterator(c / "plots")) {
    pngs += e.path().extension() == ".png";
    svgs += e.path().extension() == ".svg";
  }
  EXPECT_GT(pngs, 0);
  EXPECT_EQ(pngs, svgs);  // every plot in both formats
  const nlohmann::json compare = nlohmann::json::parse(ReadFile(c / "compare.json"));
  EXPECT_EQ(compare.at("runs").size(), 4u);
  EXPECT_EQ(compare.at("seeds"), nlohmann::json::array({1, 2}));
  // Finding (a) at 60 minutes, the runs' end: comp1 − proposed in the fleet's mean energy, paired
  // by seed, is the runs' own figure (summary.json's UAV energies).
  const auto fleet_kj = [&](const std::string& policy, int seed) {
    const nlohmann::json summary = nlohmann::json::parse(
        ReadFile(c / "runs" / (policy + "-s" + std::to_string(seed)) / "summary.json"));
    double sum = 0.0;
    for (const nlohmann::json& u : summary.at("uavs")) sum += u.at("energy_j").get<double>();
    return sum / static_cast<double>(summary.at("uavs").size()) / 1000.0;
  };
  const double expected =
      ((fleet_kj("comp1", 1) - fleet_kj("proposed", 1)) + (fleet_kj("comp1", 2) - fleet_kj("proposed", 2))) / 2.0;
  const nlohmann::json findings = nlohmann::json::parse(ReadFile(c / "findings.json"));
  int checked = 0;
  for (const nlohmann::json& f : findings.at("findings")) {
    if (f.at("id") != "a") continue;
    for (const nlohmann::json& view : f.at("views")) {
      if (view.at("view") != "60-end") continue;
      const nlohmann::json& test = view.at("tests").at(0);
      EXPECT_EQ(test.at("other"), "proposed");
      EXPECT_EQ(test.at("n").get<int>(), 2);
      EXPECT_NEAR(test.at("mean").get<double>(), expected, 1e-5);  // telemetry.csv prints to the mJ
      ++checked;
    }
    EXPECT_EQ(f.at("views").back().at("status"), "not checked");  // no run reaches 100 minutes
  }
  EXPECT_EQ(checked, 1);
}

TEST_F(CliTest, CompareRejectsAnUnknownPolicyBeforeFlying) {
  const Result r = Uavsim({"compare", "--no-train", "--policies", "proposed,greedy", "--out", "c"});
  EXPECT_EQ(r.status, kBadInput) << r.output;
  EXPECT_TRUE(Mentions(r.output, "greedy")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

// ---------------------------------------------------------------------------------------------
// A short run.

TEST_F(CliTest, QuietRunWritesExactlyTheRunFolder) {
  const Result r = Uavsim({"run", "--duration", "5", "--out", "run1", "--quiet", "--no-render"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet: nothing at all, on either stream
  const fs::path run = dir_ / "run1";
  EXPECT_EQ(Entries(run), (std::set<std::string>{"contents.csv", "decisions.csv", "events.csv", "predictions.csv", "report",
                                                 "report.html", "scenario.toml", "summary.json",
                                                 "telemetry.csv", "towers.csv"}));

  // The resolved scenario repeats the run: it is the paper scenario's.
  EXPECT_EQ(ReadFile(run / "scenario.toml"), LoadPaperScenario().resolved_toml);

  const std::vector<std::string> rows = Lines(ReadFile(run / "telemetry.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(
      rows[0],
      "t_s,uav,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,thrust_n,power_w,energy_j,soc,mode,voltage_v,current_a");
  EXPECT_EQ(rows[0], records::kTelemetryHeader);
  // t = 0, 1, ..., 5 s at 1 Hz for 10 UAVs, after the header.
  ASSERT_EQ(rows.size(), 1u + 10u * 6u);
  for (int second = 0; second <= 5; ++second) {
    for (int uav = 0; uav < 10; ++uav) {
      const std::string& row = rows[1 + 10 * second + uav];
      const std::string prefix = std::to_string(second) + ".000," + std::to_string(uav) + ",";
      EXPECT_EQ(row.rfind(prefix, 0), 0u) << "row " << 1 + 10 * second + uav << ": " << row;
    }
  }

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
  // 1e-9 s: 1200 ticks of 1/240 s, only rounding to absorb (one tick would be 4e-3 s).
  EXPECT_NEAR(summary.at("sim_time_s").get<double>(), 5.0, 1e-9);
  // The real-time factor is simulated over wall time, whatever the wall time was.
  const double wall_s = summary.at("wall_time_s").get<double>();
  ASSERT_GT(wall_s, 0.0);
  EXPECT_NEAR(summary.at("realtime_factor").get<double>() * wall_s, 5.0, 1e-9);
  EXPECT_EQ(summary.at("uavs_alive").get<int>(), 10);
  const nlohmann::json& uavs = summary.at("uavs");
  ASSERT_TRUE(uavs.is_array());
  ASSERT_EQ(uavs.size(), 10u);
  // Epoch 1's decisions: a UAV matched to no tower hovers at its first waypoint, the others set
  // off for their tower.
  std::set<int> hovering;
  for (const std::string& row : Lines(ReadFile(run / "decisions.csv"))) {
    const std::vector<std::string> f = Fields(row);  // epoch,t_s,uav,tower,...
    if (f.at(0) == "1" && f.at(3) == "-1") hovering.insert(std::stoi(f.at(2)));
  }
  ASSERT_FALSE(hovering.empty());
  ASSERT_LT(hovering.size(), 10u);
  const double capacity_j = 5870 * 3.6 * 17.4;  // 367,697 J (docs/model.md, battery)
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    SCOPED_TRACE("uav " + std::to_string(j));
    const double drawn = capacity_j - uavs[j].at("energy_j").get<double>();
    if (hovering.contains(static_cast<int>(j))) {
      // Five seconds at P(0) = 128.92 W (two printed decimals: 0.025 J).
      EXPECT_NEAR(drawn, 5.0 * 128.92, 5.0 * 0.005);
    } else {
      // Speeding up from rest at 4 m/s^2, they pass P(V)'s minimum (105.60 W at 8.33 m/s) and
      // reach 20 m/s only at the end: more than 5 s at the minimum, less than hovering would
      // draw (598-600 J measured).
      EXPECT_GT(drawn, 5.0 * 105.60);
      EXPECT_LT(drawn, 5.0 * 128.92);
    }
  }
}

TEST_F(CliTest, TheCityFliesItsFirstEpochWithoutACollision) {
  // The built-in city (1,000 UAVs, 100 towers of 5 panels, 12.5 km): its first epoch, as CI can
  // afford it (docs/model.md section 2, "Generated scenarios").
  const Result r = Uavsim({"run", "city", "--duration", "600", "--out", "city", "--quiet", "--no-render", "--no-report"});
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path run = dir_ / "city";
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
  EXPECT_EQ(summary.at("scenario"), "city");
  EXPECT_EQ(summary.at("uavs").size(), 1000u);
  EXPECT_EQ(summary.at("tower_frames").size(), 100u);
  EXPECT_EQ(summary.at("uav_collisions").get<int>(), 0) << summary.at("uav_collision_events").dump();
  EXPECT_TRUE(summary.at("numerical_faults").empty());
  EXPECT_EQ(summary.at("uavs_alive").get<int>(), 1000);
  EXPECT_GT(summary.at("separation_conflicts").get<long>(), 0);
  int landings = 0;
  for (const nlohmann::json& u : summary.at("uavs")) landings += u.at("charging_sessions").get<int>();
  // telemetry: t = 0..600 s at 1 Hz for 1,000 UAVs.
  EXPECT_EQ(Lines(ReadFile(run / "telemetry.csv")).size(), 1u + 1000u * 601u);
  // decisions.csv: epoch 1, one row per UAV; each tower gets at most its 5 panels; the decision
  // names its solver and proves a gap in [0, 1).
  const std::vector<std::string> rows = Lines(ReadFile(run / "decisions.csv"));
  ASSERT_EQ(rows.size(), 1u + 1000u);
  EXPECT_EQ(rows[0], records::kDecisionsHeader);
  std::map<int, int> per_tower;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = Fields(rows[i]);  // ...,solver,nodes,gap,decide_wall_s
    ASSERT_EQ(f.size(), 11u) << rows[i];
    EXPECT_TRUE(f[7] == "exact" || f[7] == "anytime") << rows[i];
    const double gap = std::stod(f[9]);
    EXPECT_GE(gap, 0.0);
    EXPECT_LT(gap, 1.0);
    if (f[3] != "-1") ++per_tower[std::stoi(f[3])];
  }
  int matched = 0;
  for (const auto& [tower, uavs] : per_tower) {
    EXPECT_LE(uavs, 5) << "tower " << tower;
    matched += uavs;
  }
  // Every UAV sent to a tower in epoch 1 landed on its panel within the epoch.
  EXPECT_GT(matched, 0);
  EXPECT_EQ(landings, matched);
}

TEST_F(CliTest, RunWithoutQuietReportsTheFolder) {
  const Result r = Uavsim({"run", "--duration", "1", "--out", "run2", "--no-render"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Mentions(r.output, "run written to run2")) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "run2" / "summary.json"));
}

TEST_F(CliTest, RunRefusesUnstableGainsBeforeFlying) {
  // The gains that once flew four UAVs into the ground with full batteries and no word why.
  const Result r = Uavsim({"run", "--duration", "30", "--out", "unstable", "--no-render", "--set",
                           "controller.rate_gain=1000", "--set", "controller.attitude_gain=500"});
  EXPECT_EQ(r.status, kBadInput) << r.output;
  EXPECT_TRUE(Mentions(r.output, "'controller.rate_gain' = 1000")) << r.output;
  EXPECT_TRUE(Mentions(r.output, "rate_gain must be below 139.1")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "unstable"));
}

// ---------------------------------------------------------------------------------------------
// uavsim power.

TEST_F(CliTest, ScheduleDecidesADumpedStateAndRejectsBadOnes) {
  ASSERT_EQ(Uavsim({"run", "--duration", "601", "--dump-states", "--out", "s", "--quiet", "--no-render"}).status, 0);
  const fs::path state = dir_ / "s" / "states" / "epoch_2.json";
  ASSERT_TRUE(fs::exists(state));
  const Result r = Uavsim({"schedule", "--state", state.string(), "--policy", "comp1"});
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json decision = nlohmann::json::parse(r.output);
  // Every panel taken (five towers, one panel each): after an epoch of flight every UAV gains by
  // charging, so comp1, which weighs energy alone, fills them all, each UAV once, each tower once.
  ASSERT_EQ(decision.at("matching").size(), 5u) << decision.dump();
  std::set<int> uavs, towers;
  for (const auto& a : decision["matching"]) {
    const int uav = a.at("uav").get<int>(), tower = a.at("tower").get<int>();
    EXPECT_TRUE(uav >= 0 && uav < 10) << uav;
    EXPECT_TRUE(tower >= 0 && tower < 5) << tower;
    uavs.insert(uav);
    towers.insert(tower);
  }
  EXPECT_EQ(uavs.size(), 5u);
  EXPECT_EQ(towers.size(), 5u);
  // comp1 weighs energy only: its reward is its power term.
  EXPECT_DOUBLE_EQ(decision.at("reward").get<double>(), decision.at("r_power").get<double>());
  // The paper's size is decided exactly within the default budget: no gap, the bound is the reward.
  EXPECT_EQ(decision.at("solver"), "exact");
  EXPECT_EQ(decision.at("gap").get<double>(), 0.0);
  EXPECT_EQ(decision.at("upper_bound").get<double>(), decision.at("reward").get<double>());
  EXPECT_GT(decision.at("nodes").get<long>(), 0);
  EXPECT_GT(decision.at("wall_s").get<double>(), 0.0);
  // A budget too small for the search stops it: the same state decided anytime, within the bound.
  const Result tight = Uavsim({"schedule", "--state", state.string(), "--policy", "comp1", "--time-budget", "1e-7"});
  ASSERT_EQ(tight.status, 0) << tight.output;
  const nlohmann::json anytime = nlohmann::json::parse(tight.output);
  EXPECT_EQ(anytime.at("solver"), "anytime");
  EXPECT_LE(anytime.at("reward").get<double>(), decision.at("reward").get<double>());
  EXPECT_GE(anytime.at("upper_bound").get<double>(), decision.at("reward").get<double>());
  const Result no_budget = Uavsim({"schedule", "--state", state.string(), "--time-budget", "0"});
  EXPECT_EQ(no_budget.status, kBadInput);
  EXPECT_TRUE(Mentions(no_budget.output, "--time-budget")) << no_budget.output;

  // Bad input: exit status 2 and a message naming the file and the problem.
  nlohmann::json bad = nlohmann::json::parse(ReadFile(state));
  bad["uavs"][3]["energy_j"] = -5;
  {
    std::ofstream(dir_ / "negative.json") << bad.dump();
  }
  const Result negative = Uavsim({"schedule", "--state", "negative.json"});
  EXPECT_EQ(negative.status, kBadInput);
  EXPECT_TRUE(Mentions(negative.output, "negative.json")) << negative.output;
  EXPECT_TRUE(Mentions(negative.output, "uavs[3].energy_j")) << negative.output;
  {
    std::ofstream(dir_ / "broken.json") << "{\"epoch_s\": 600,";
  }
  const Result broken = Uavsim({"schedule", "--state", "broken.json"});
  EXPECT_EQ(broken.status, kBadInput);
  EXPECT_TRUE(Mentions(broken.output, "broken.json")) << broken.output;
  const Result policy = Uavsim({"schedule", "--state", state.string(), "--policy", "greedy"});
  EXPECT_EQ(policy.status, kBadInput);
  EXPECT_TRUE(Mentions(policy.output, "--policy greedy")) << policy.output;

  // The fleet's own ids: UAV j as 500 + 3 j, tower i as 70 + i. The same decision, in those ids.
  nlohmann::json named = nlohmann::json::parse(ReadFile(state));
  for (auto& u : named["uavs"]) u["id"] = 500 + 3 * u["id"].get<int>();
  for (auto& t : named["towers"]) t["id"] = 70 + t["id"].get<int>();
  {
    std::ofstream(dir_ / "named.json") << named.dump();
  }
  const Result by_name = Uavsim({"schedule", "--state", "named.json", "--policy", "comp1"});
  ASSERT_EQ(by_name.status, 0) << by_name.output;
  std::set<std::pair<int, int>> expected, got;
  for (const auto& a : decision["matching"]) expected.insert({500 + 3 * a["uav"].get<int>(), 70 + a["tower"].get<int>()});
  const nlohmann::json by_name_decision = nlohmann::json::parse(by_name.output);
  for (const auto& a : by_name_decision["matching"]) got.insert({a["uav"].get<int>(), a["tower"].get<int>()});
  EXPECT_EQ(got, expected) << by_name.output;
  named["uavs"][4]["id"] = named["uavs"][2]["id"];
  {
    std::ofstream(dir_ / "twice.json") << named.dump();
  }
  const Result twice = Uavsim({"schedule", "--state", "twice.json"});
  EXPECT_EQ(twice.status, kBadInput);
  EXPECT_TRUE(Mentions(twice.output, "uavs[4].id = 506: duplicate id; uavs[2] has it")) << twice.output;
}

TEST_F(CliTest, RunRendersItsDatasetAndRenderRepeatsItFromTheRecords) {
  // Two minutes of the paper scenario: every UAV captures over its first region.
  ASSERT_EQ(Uavsim({"run", "--duration", "120", "--out", "r", "--quiet", "--test-frames", "2"}).status, 0);
  const fs::path dataset = dir_ / "r" / "dataset";
  ASSERT_TRUE(fs::exists(dataset / "manifest.jsonl"));
  const std::vector<std::string> lines = Lines(ReadFile(dataset / "manifest.jsonl"));
  // Contents on board at the end are undelivered; with 2 test frames a class, 6 test frames.
  int undelivered = 0, test = 0;
  for (const std::string& line : lines) {
    const nlohmann::json frame = nlohmann::json::parse(line);
    const std::string file = frame.at("file").get<std::string>();
    EXPECT_TRUE(fs::exists(dataset / file)) << file;
    undelivered += file.rfind("undelivered/", 0) == 0;
    test += file.rfind("test/", 0) == 0;
  }
  EXPECT_GT(undelivered, 0);
  EXPECT_EQ(test, 6);

  // Rendering again from the records at the run's size gives the run's dataset, byte for byte.
  ASSERT_EQ(Uavsim({"render", "r", "--test-frames", "2", "--out", "again0", "--quiet"}).status, 0);
  EXPECT_EQ(ReadFile(dir_ / "again0" / "dataset" / "manifest.jsonl"), ReadFile(dataset / "manifest.jsonl"));
  for (const std::string& line : lines) {
    const std::string file = nlohmann::json::parse(line).at("file").get<std::string>();
    EXPECT_EQ(ReadFile(dir_ / "again0" / "dataset" / file), ReadFile(dataset / file)) << file;
  }
  // At another size, twice: the same bytes.
  for (const char* out : {"again1", "again2"}) {
    const Result r = Uavsim({"render", "r", "--width", "64", "--height", "48", "--test-frames", "1",
                             "--out", out, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(ReadFile(dir_ / "again1" / "dataset" / "manifest.jsonl"),
            ReadFile(dir_ / "again2" / "dataset" / "manifest.jsonl"));
  EXPECT_NE(ReadFile(dir_ / "again1" / "dataset" / "manifest.jsonl").find("\"width\":64"), std::string::npos);

  // A run folder without its captures: a clear message and exit status 2.
  fs::remove(dir_ / "r" / "contents.csv");
  const Result broken = Uavsim({"render", "r"});
  EXPECT_EQ(broken.status, kBadInput);
  EXPECT_TRUE(Mentions(broken.output, "contents.csv")) << broken.output;
}

TEST_F(CliTest, RunWritesAVideoWhenAsked) {
  // 120 s at 60x and 30 frames/s: a frame every 2 s, t = 0 included.
  const Result r = Uavsim({"run", "--duration", "120", "--video", "--no-render", "--out", "v", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet silences libav's encoder log too
  const std::string video = ReadFile(dir_ / "v" / "video.mp4");
  ASSERT_GT(video.size(), 1000u);
  EXPECT_EQ(video.substr(4, 4), "ftyp");  // an MP4 file
  EXPECT_FALSE(fs::exists(dir_ / "v" / "video.mp4.tmp"));
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir_ / "v" / "summary.json"));
  EXPECT_EQ(summary.at("video_frames").get<int>(), 61);
}

/// The frame size an MP4 file's first track header (ISO/IEC 14496-12 `tkhd`) gives, or (0, 0).
std::pair<int, int> Mp4TrackSize(const std::string& mp4) {
  const std::size_t at = mp4.find("tkhd");
  if (at == std::string::npos || at + 4 >= mp4.size()) return {0, 0};
  // After the type: version and flags (4 bytes), times, track id and duration (20 bytes, 32 in
  // version 1), reserved, layer, group, volume (16), the matrix (36), then width and height as
  // big-endian 16.16 fixed point.
  const std::size_t size_at = at + 4 + 4 + (mp4[at + 4] == 1 ? 32 : 20) + 16 + 36;
  if (size_at + 8 > mp4.size()) return {0, 0};
  auto u16 = [&](std::size_t i) {
    return static_cast<unsigned char>(mp4[i]) << 8 | static_cast<unsigned char>(mp4[i + 1]);
  };
  return {u16(size_at), u16(size_at + 4)};
}

TEST_F(CliTest, RunWritesAUavsOnboardVideoBesideTheOverview) {
  const Result r = Uavsim({"run", "--duration", "120", "--video", "--onboard-video", "3", "--no-render",
                           "--out", "v", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");
  const std::string overview = ReadFile(dir_ / "v" / "video.mp4");
  const std::string onboard = ReadFile(dir_ / "v" / "onboard_3.mp4");
  ASSERT_GT(onboard.size(), 1000u);
  EXPECT_EQ(onboard.substr(4, 4), "ftyp");
  EXPECT_FALSE(fs::exists(dir_ / "v" / "onboard_3.mp4.tmp"));
  EXPECT_EQ(Mp4TrackSize(overview), std::make_pair(1280, 720));
  EXPECT_EQ(Mp4TrackSize(onboard), std::make_pair(640, 480));
  // Both sampled at the same ticks: a frame every 2 s, t = 0 included.
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir_ / "v" / "summary.json"));
  EXPECT_EQ(summary.at("video_frames").get<int>(), 61);
  EXPECT_EQ(summary.at("onboard_video_frames").get<int>(), 61);
  EXPECT_EQ(summary.at("onboard_video_uav").get<int>(), 3);

  // Without --video, the onboard video alone.
  ASSERT_EQ(Uavsim({"run", "--duration", "10", "--onboard-video", "0", "--no-render", "--out", "o", "--quiet"}).status, 0);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "o" / "onboard_0.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "o" / "video.mp4"));
  const nlohmann::json alone = nlohmann::json::parse(ReadFile(dir_ / "o" / "summary.json"));
  EXPECT_EQ(alone.at("onboard_video_frames").get<int>(), 6);
  EXPECT_FALSE(alone.contains("video_frames"));
}

TEST_F(CliTest, PowerPrintsTheZeng2019Curve) {
  const Result r = Uavsim({"power", "--preset", "zeng2019", "--speeds", "0:20:10"});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> lines = Lines(r.output);
  ASSERT_EQ(lines.size(), 4u) << r.output;
  EXPECT_EQ(lines[0], "speed_mps,power_w");
  std::vector<double> speeds, powers;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    double v = 0.0, p = 0.0;
    char extra = 0;
    ASSERT_EQ(std::sscanf(lines[i].c_str(), "%lf,%lf%c", &v, &p, &extra), 2) << lines[i];
    speeds.push_back(v);
    powers.push_back(p);
  }
  EXPECT_EQ(speeds, (std::vector<double>{0.0, 10.0, 20.0}));
  // Hover and 20 m/s power of zeng2019 (W = 20 N, v_0 = 4.03), quoted to 3 decimals: 1e-3.
  EXPECT_NEAR(powers[0], 168.484, 1e-3);
  EXPECT_NEAR(powers[2], 178.296, 1e-3);
  // Between the two, the curve dips below both (minimum-power speed near 10 m/s).
  EXPECT_NEAR(powers[1], 126.029, 1e-3);
}

TEST_F(CliTest, PowerRejectsAnUnknownPresetNamingTheAllowedOnes) {
  const Result r = Uavsim({"power", "--preset", "zeng2020"});
  EXPECT_EQ(r.status, kBadInput) << r.output;
  for (const char* part : {"--preset zeng2020", "default", "paper-printed", "zeng2019"}) {
    EXPECT_TRUE(Mentions(r.output, part)) << part << " not in:\n" << r.output;
  }
  EXPECT_FALSE(Mentions(r.output, "speed_mps,power_w")) << r.output;
}

TEST_F(CliTest, PowerRejectsBadSpeeds) {
  for (const char* speeds : {"5:1:1", "0:10", "0:10:0", "-1:10:1", "a:b:c", "0:10:1x", "0:1e9:1"}) {
    SCOPED_TRACE(speeds);
    const Result r = Uavsim({"power", "--speeds", speeds});
    EXPECT_EQ(r.status, kBadInput) << r.output;
    EXPECT_TRUE(Mentions(r.output, std::string("--speeds ") + speeds)) << r.output;
    EXPECT_TRUE(Mentions(r.output, "A:B:STEP")) << r.output;
  }
}

// ---------------------------------------------------------------------------------------------
// Help.

TEST_F(CliTest, HelpExitsZero) {
  const Result top = Uavsim({"--help"});
  EXPECT_EQ(top.status, 0) << top.output;
  // Every subcommand on a line of its own, in the table's order (app/main.cpp).
  std::size_t at = 0;
  for (const char* name : {"run", "scenario", "render", "power", "schedule", "bench", "train",
                           "compare", "policies", "export", "sweep"}) {
    at = top.output.find("\n  " + std::string(name) + " ", at);
    EXPECT_NE(at, std::string::npos) << name << " is not listed in order:\n" << top.output;
  }
  const Result run = Uavsim({"run", "--help"});
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(Mentions(run.output, "--duration")) << run.output;
  EXPECT_TRUE(Mentions(run.output, "--set")) << run.output;
}

TEST_F(CliTest, ScenarioPrintsAResolvedScenarioThePaperBaseAndTheKeys) {
  const Result city = Uavsim({"scenario", "city", "--set", "fleet.uavs=20"});
  ASSERT_EQ(city.status, 0) << city.output;
  EXPECT_EQ(city.output, LoadBuiltinScenario("city", {{"fleet.uavs", "20"}}).resolved_toml);
  const Result base = Uavsim({"scenario", "--base"});
  ASSERT_EQ(base.status, 0) << base.output;
  EXPECT_EQ(base.output, PaperScenarioToml());
  const Result keys = Uavsim({"scenario", "--keys"});
  ASSERT_EQ(keys.status, 0) << keys.output;
  EXPECT_TRUE(Mentions(keys.output, "fleet.altitude_m")) << keys.output;
  EXPECT_TRUE(Mentions(keys.output, "(0, 10000]")) << keys.output;
  const Result markdown = Uavsim({"scenario", "--keys", "--markdown"});
  EXPECT_EQ(markdown.output, ScenarioKeysMarkdown());
}

TEST_F(CliTest, PoliciesListTheRegistryWithNoChargingFirst) {
  const Result r = Uavsim({"policies", "--json"});
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json list = nlohmann::json::parse(r.output);
  std::vector<std::string> names;
  for (const auto& p : list) names.push_back(p["name"]);
  std::vector<std::string> expected = scheduler::PolicyNames();
  expected.insert(expected.begin(), "none");
  EXPECT_EQ(names, expected);
  EXPECT_EQ(list[1]["colour"], scheduler::PolicyRegistry().front().colour);
  EXPECT_TRUE(list[1]["paper"].get<bool>());
  EXPECT_FALSE(list[0]["paper"].get<bool>());
  const Result text = Uavsim({"policies"});
  EXPECT_TRUE(Mentions(text.output, "lookahead")) << text.output;
}

TEST_F(CliTest, ScenarioRejectsBadInputWithStatus2) {
  const Result alone = Uavsim({"scenario", "--markdown"});
  EXPECT_EQ(alone.status, kBadInput) << alone.output;
  EXPECT_TRUE(Mentions(alone.output, "--keys")) << alone.output;
  const Result unknown = Uavsim({"scenario", "--set", "fleet.bogus=1"});
  EXPECT_EQ(unknown.status, kBadInput) << unknown.output;
  EXPECT_TRUE(Mentions(unknown.output, "unknown key 'fleet.bogus'")) << unknown.output;
  const Result missing = Uavsim({"scenario", "no_such.toml"});
  EXPECT_EQ(missing.status, kBadInput) << missing.output;
  EXPECT_TRUE(Mentions(missing.output, "'no_such.toml' is neither a scenario file nor a built-in scenario"))
      << missing.output;
}

TEST_F(CliTest, ExportReadsARunFolderBackAsTheReportsRead) {
  ASSERT_EQ(Uavsim({"run", "--duration", "30", "--out", "r", "--quiet", "--no-render", "--no-report"}).status, 0);
  const Result r = Uavsim({"export", "r", "--json"});
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json run = nlohmann::json::parse(r.output);
  EXPECT_EQ(run.at("summary"), nlohmann::json::parse(ReadFile(dir_ / "r" / "summary.json")));
  const nlohmann::json& energy = run.at("fleet_energy");
  EXPECT_EQ(energy.at("uavs").get<int>(), 10);
  // telemetry.csv has a row of each UAV every telemetry period: one time per row of UAV 0.
  // Each time's fleet energy is the least, mean and most of the UAVs' energy_j at that time.
  std::map<std::string, std::vector<double>> energy_at;  // t_s as written: every UAV's energy_j
  std::vector<std::string> times;
  const std::vector<std::string> rows = Lines(ReadFile(dir_ / "r" / "telemetry.csv"));
  ASSERT_GT(rows.size(), 1u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = Fields(rows[i]);
    if (energy_at.find(f.at(0)) == energy_at.end()) times.push_back(f.at(0));
    energy_at[f.at(0)].push_back(std::stod(f.at(11)));
  }
  ASSERT_EQ(energy.at("t_s").size(), times.size());
  for (const std::size_t k : {std::size_t{0}, times.size() / 2, times.size() - 1}) {
    const std::vector<double>& e = energy_at[times[k]];
    ASSERT_EQ(e.size(), 10u) << times[k];
    const double mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
    EXPECT_NEAR(energy.at("t_s")[k].get<double>(), std::stod(times[k]), 1e-9);
    EXPECT_NEAR(energy.at("min_j")[k].get<double>(), *std::min_element(e.begin(), e.end()), 1e-6);
    EXPECT_NEAR(energy.at("mean_j")[k].get<double>(), mean, 1e-6);
    EXPECT_NEAR(energy.at("max_j")[k].get<double>(), *std::max_element(e.begin(), e.end()), 1e-6);
  }
  // The fleet drains unevenly by the end: the three series are three.
  EXPECT_LT(energy.at("min_j").back().get<double>(), energy.at("max_j").back().get<double>());
  EXPECT_EQ(run.at("tower_frames").at("frames").size(), run.at("summary").at("tower_frames").size());

  const Result overview = Uavsim({"export", "r"});
  ASSERT_EQ(overview.status, 0) << overview.output;
  EXPECT_TRUE(Mentions(overview.output, "10 UAVs")) << overview.output;

  fs::remove(dir_ / "r" / "towers.csv");
  const Result incomplete = Uavsim({"export", "r", "--json"});
  EXPECT_EQ(incomplete.status, kBadInput) << incomplete.output;
  EXPECT_TRUE(Mentions(incomplete.output, "towers.csv: no such file")) << incomplete.output;
  const Result missing = Uavsim({"export", "nowhere"});
  EXPECT_EQ(missing.status, kBadInput) << missing.output;
  EXPECT_TRUE(Mentions(missing.output, "nowhere: no such folder")) << missing.output;
}

TEST_F(CliTest, BenchPythonTimesBothFlightsAndTheirRatio) {
  const Result r = Uavsim({"bench", "python", "--seconds", "60", "--repeats", "1", "--vec-envs", "2", "--vec-seconds",
                           "0.1", "--json"});
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j.at("simulated_s").get<double>(), 60.0);
  EXPECT_GT(j.at("cli_s").get<double>(), 0.0);
  EXPECT_GT(j.at("python_s").get<double>(), 0.0);
  EXPECT_NEAR(j.at("ratio").get<double>(), j.at("python_s").get<double>() / j.at("cli_s").get<double>(), 1e-3);
  EXPECT_EQ(j.at("vec_envs").get<int>(), 2);
  // An epoch predicted is microseconds, an epoch flown a tenth of a second at least.
  EXPECT_GT(j.at("vec_fast_epochs_per_s").get<double>(), 10.0 * j.at("vec_physical_epochs_per_s").get<double>());
  EXPECT_GT(j.at("vec_physical_epochs_per_s").get<double>(), 0.0);
}

TEST_F(CliTest, VersionSaysWhereTheDataIs) {
  const Result r = Uavsim({"--version"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Mentions(r.output, "uavsim 0.")) << r.output;
  EXPECT_TRUE(Mentions(r.output, "data: ")) << r.output;
}

// libtorch is loaded by the first training, not when the program starts (docs/learning.md,
// "libtorch on demand"): the dynamic loader's log of the files it opens for `uavsim --version`.
TEST_F(CliTest, StartsWithoutLibtorch) {
  const Result r = Shell("LD_DEBUG=files " + CommandLine({"--version"}));
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(Mentions(r.output, "libOSMesa.so")) << "no loader's log: " << r.output.substr(0, 400);
  EXPECT_FALSE(Mentions(r.output, "libtorch")) << "uavsim --version loaded libtorch";
  EXPECT_FALSE(Mentions(r.output, "libuavsim_learning_torch")) << "uavsim --version loaded the training module";
}

TEST_F(CliTest, NoSubcommandIsBadInput) {
  const Result r = Uavsim({});
  EXPECT_EQ(r.status, kBadInput) << r.output;
  EXPECT_TRUE(Mentions(r.output, "subcommand")) << r.output;
}

}  // namespace
}  // namespace uavsim::engine
