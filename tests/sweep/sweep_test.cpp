// Sweeps (docs/sweeps.md): the file's checks with file:line, the points of a grid, results.csv
// from run folders, and sweeps flown by the program (UAVSIM_BIN): a failing point recorded, a
// sweep killed half way and started again ending where an uninterrupted one ends, to the byte.
#include "uavsim/sweep/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"

namespace uavsim::sweep {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::ScratchDir;

constexpr const char* kSmall = R"([sweep]
name = "small"
policies = ["proposed", "comp3"]
seeds = [1, 2]
duration_s = 600
[sweep.grid]
"fleet.cruise_speed_mps" = [15.0, 20.0]
)";

fs::path Program() {
  const char* bin = std::getenv("UAVSIM_BIN");
  return bin == nullptr ? fs::path() : fs::path(bin);
}

/// A sweep into `out` on two jobs, each run flown by the program under test.
SweepOptions Into(const fs::path& out) {
  SweepOptions options;
  options.out_dir = out;
  options.jobs = 2;
  options.program = Program();
  return options;
}

class SweepTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  /// The message LoadSweepFile throws for `text`, or "" when it loads.
  std::string ErrorOf(const std::string& text) const {
    try {
      LoadSweepFile(Write("bad.toml", text));
    } catch (const SweepError& e) {
      return e.what();
    }
    return "";
  }
  ScratchDir dir_{"sweep_test"};
};

TEST_F(SweepTest, TheFileLoadsWithItsSeedsGridAndSet) {
  const SweepSpec spec = LoadSweepFile(
      Write("s.toml", std::string(kSmall) + "[sweep.set]\n\"fleet.altitude_m\" = 120.0\n"));
  EXPECT_EQ(spec.name, "small");
  EXPECT_EQ(spec.policies, (std::vector<std::string>{"proposed", "comp3"}));
  EXPECT_EQ(spec.seeds, (std::vector<std::int64_t>{1, 2}));
  ASSERT_TRUE(spec.duration_s);
  EXPECT_EQ(*spec.duration_s, 600.0);
  ASSERT_EQ(spec.grid.size(), 1u);
  EXPECT_EQ(spec.grid[0].values, (std::vector<std::string>{"15.0", "20.0"}));
  ASSERT_EQ(spec.set.size(), 1u);
  EXPECT_EQ(spec.set[0].value, "120.0");
  const SweepSpec counted =
      LoadSweepFile(Write("n.toml", "[sweep]\nname = \"n\"\npolicies = [\"none\"]\nseeds = 3\n"));
  EXPECT_EQ(counted.seeds, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_FALSE(counted.render);
  const SweepSpec trained = LoadSweepFile(
      Write("t.toml", "[sweep]\nname = \"t\"\npolicies = [\"none\"]\nseeds = 1\ntrain = true\n"));
  EXPECT_TRUE(trained.render);  // training needs the dataset
}

TEST_F(SweepTest, BadFilesNameTheLineAndWhatIsAllowed) {
  const std::string head = "[sweep]\nname = \"b\"\npolicies = [\"proposed\"]\nseeds = 2\n";
  struct Case {
    std::string text, line, words;
  };
  const std::vector<Case> cases = {
      {head + "speed = 3\n", ":5:", "key 'speed' is not allowed in [sweep]"},
      {"[sweep]\nname = \"b\"\npolicies = [\"greedy\"]\nseeds = 2\n", ":3:", "comp3"},
      {head + "[sweep.grid]\n\"fleet.speed\" = [1.0]\n", ":6:", "not a scenario key"},
      {head + "[sweep.grid]\n\"fleet.altitude_m\" = []\n", ":6:", "non-empty list"},
      {head + "[sweep.set]\n\"fleet.altitude_m\" = 90.0\n[sweep.grid]\n\"fleet.altitude_m\" = "
              "[80.0]\n",
       ":8:", "one place"},
      {"[sweep]\nname = \"b\"\npolicies = [\"proposed\"]\nseeds = [1, 1]\n", ":4:", "seed 1 twice"},
      {"[sweep]\nname = \"b\"\npolicies = [\"proposed\"]\nseeds = 0\n", ":4:", "1 to 100000"},
      {head + "duration_s = -5\n", ":5:", "> 0"},
      {head + "render = \"yes\"\n", ":5:", "true or false"},
      {"[sweep]\npolicies = [\"proposed\"]\nseeds = 2\n", ":1:", "needs 'name'"},
      {"[sweep]\nname = \"b\"\nseeds = 2\n", ":1:", "needs 'policies'"},
      {"[other]\nx = 1\n", ":1:", "table [other] is not allowed; a sweep file holds [sweep]"},
      {"[sweep\n", ":1:", "expected ']'"},  // toml++'s own words
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_NE(error.find((dir_ / "bad.toml").string() + c.line), std::string::npos)
        << c.text << "\n"
        << error;
    EXPECT_NE(error.find(c.words), std::string::npos) << c.text << "\n" << error;
  }
  EXPECT_EQ(ErrorOf(head), "");  // the cases' common head is a good file
}

TEST_F(SweepTest, PointsAreTheGridsProductThenPoliciesThenSeeds) {
  SweepSpec spec =
      LoadSweepFile(Write("s.toml", std::string(kSmall) + "\"towers.panels\" = [1, 2, 3]\n"));
  const std::vector<SweepPoint> points = Points(spec);
  ASSERT_EQ(points.size(), 2u * 3u * 2u * 2u);
  EXPECT_EQ(points[0].id, "g0-proposed-s1");
  EXPECT_EQ(points[1].id, "g0-proposed-s2");
  EXPECT_EQ(points[2].id, "g0-comp3-s1");
  EXPECT_EQ(points[4].id, "g1-proposed-s1");
  EXPECT_EQ(points[4].grid_values,
            (std::vector<std::string>{"15.0", "2"}));  // the last key fastest
  EXPECT_EQ(points.back().grid_values, (std::vector<std::string>{"20.0", "3"}));
  EXPECT_EQ(points.back().id, "g5-comp3-s2");
  spec.grid.clear();
  EXPECT_EQ(Points(spec).front().id, "proposed-s1");
}

TEST_F(SweepTest, ResultsHoldEverySummaryScalarButTheWallClock) {
  SweepSpec spec = LoadSweepFile(Write("s.toml", kSmall));
  std::vector<SweepPoint> points = Points(spec);
  points.resize(2);
  fs::create_directories(dir_ / "runs" / points[0].id);
  Write(
      "runs/" + points[0].id + "/summary.json",
      R"({"scenario": "paper", "seed": 1, "policy": "proposed", "wall_time_s": 3.2, "realtime_factor": 180.0,
            "uavs_alive": 10, "mean_soc": 0.5, "note": "a, \"b\"", "tower_frames": [1, 2]})");
  const std::vector<PointResult> results = {{PointResult::Status::kDone, "", 3.2},
                                            {PointResult::Status::kFailed, "key 'x', bad", 0.0}};
  EXPECT_EQ(ResultsCsv(spec, points, results, dir_.path()),
            "point,policy,seed,fleet.cruise_speed_mps,status,error,uavs_alive,mean_soc,note\n"
            "g0-proposed-s1,proposed,1,15.0,ok,,10,0.5,\"a, \"\"b\"\"\"\n"
            "g0-proposed-s2,proposed,2,15.0,failed,\"key 'x', bad\",,,\n");
}

TEST_F(SweepTest, AFailingPointIsRecordedAndTheSweepGoesOn) {
  ASSERT_FALSE(Program().empty()) << "UAVSIM_BIN must name the uavsim program";
  const SweepSpec spec = LoadSweepFile(Write("f.toml", R"([sweep]
name = "f"
policies = ["nearest"]
seeds = [1]
duration_s = 600
[sweep.grid]
"fleet.altitude_m" = [100.0, -5.0]
)"));
  const SweepResult r = RunSweep(spec, Into(dir_ / "out"));
  ASSERT_EQ(r.results.size(), 2u);
  EXPECT_EQ(r.results[0].status, PointResult::Status::kDone);
  EXPECT_EQ(r.results[1].status, PointResult::Status::kFailed);
  EXPECT_NE(r.results[1].error.find("fleet.altitude_m"), std::string::npos) << r.results[1].error;
  const std::string csv = ReadFile(dir_ / "out" / "results.csv");
  EXPECT_NE(csv.find("g1-nearest-s1,nearest,1,-5.0,failed,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "runs" / "g0-nearest-s1" / "summary.json"));
}

TEST_F(SweepTest, TheProgramRefusesABadFileWithStatus2BeforeAnyRun) {
  ASSERT_FALSE(Program().empty()) << "UAVSIM_BIN must name the uavsim program";
  const fs::path file =
      Write("bad.toml", "[sweep]\nname = \"b\"\npolicies = [\"proposed\"]\nseeds = 2\nspeed = 1\n");
  const std::string command = Program().string() + " sweep " + file.string() + " --out " +
                              (dir_ / "out").string() + " > " + (dir_ / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(ReadFile(dir_ / "log").find(file.string() + ":5: key 'speed' is not allowed"),
            std::string::npos)
      << ReadFile(dir_ / "log");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(SweepTest, ThreeMpiRanksWriteWhatOneMachineWrites) {
  ASSERT_FALSE(Program().empty()) << "UAVSIM_BIN must name the uavsim program";
  const fs::path file = Write("s.toml", kSmall);
  const SweepResult local = RunSweep(LoadSweepFile(file), Into(dir_ / "local"));
  ASSERT_TRUE(local.primary);
  // --oversubscribe: three ranks on this machine's two cores; as root in CI's containers.
  const std::string command = "mpirun --allow-run-as-root --oversubscribe -np 3 " +
                              Program().string() + " sweep " + file.string() + " --out " +
                              (dir_ / "mpi").string() + " > " + (dir_ / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadFile(dir_ / "log");
  // Each file is there (two missing files would compare equal) and the same.
  for (const char* name : {"results.csv", "sweep.toml"}) {
    const std::string local_file = ReadFile(dir_ / "local" / name);
    ASSERT_FALSE(local_file.empty()) << name;
    EXPECT_EQ(ReadFile(dir_ / "mpi" / name), local_file) << name;
  }
  for (const SweepPoint& p : local.points) {
    const std::string local_telemetry = ReadFile(dir_ / "local" / "runs" / p.id / "telemetry.csv");
    ASSERT_FALSE(local_telemetry.empty()) << p.id;
    EXPECT_EQ(ReadFile(dir_ / "mpi" / "runs" / p.id / "telemetry.csv"), local_telemetry) << p.id;
  }
  // The report of the sweep, by rank 0: each figure's interval over the seeds (scripts/report).
  EXPECT_NE(
      ReadFile(dir_ / "mpi" / "statistics.csv").find("g1,comp3,20.0,time_average_objective,2,"),
      std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "mpi" / "report.html"));
  // What the sweep says it prints once, by rank 0.
  const std::string log = ReadFile(dir_ / "log");
  for (const char* line : {"sweep small: 8 runs (", "sweep small: 8 runs, 0 failed"}) {
    ASSERT_NE(log.find(line), std::string::npos) << log;
    EXPECT_EQ(log.find(line), log.rfind(line)) << log;
  }
}

/// Starts `uavsim sweep FILE --out OUT --jobs 2 --quiet` in a process group of its own.
pid_t StartSweep(const fs::path& file, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string program = Program().string(), f = file.string(), o = out.string();
    execl(program.c_str(), program.c_str(), "sweep", f.c_str(), "--out", o.c_str(), "--jobs", "2",
          "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

TEST_F(SweepTest, AKilledSweepStartedAgainEndsWhereAnUninterruptedOneEnds) {
  ASSERT_FALSE(Program().empty()) << "UAVSIM_BIN must name the uavsim program";
  const SweepSpec spec = LoadSweepFile(Write("s.toml", kSmall));
  const SweepResult whole = RunSweep(spec, Into(dir_ / "whole"));
  for (const PointResult& p : whole.results)
    ASSERT_EQ(p.status, PointResult::Status::kDone) << p.error;

  // Killed, runs in flight and all, once the first run is finished.
  const pid_t sweep = StartSweep(dir_ / "s.toml", dir_ / "again");
  const fs::path first = dir_ / "again" / "runs" / whole.points[0].id / "summary.json";
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(first) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(first));
  kill(-sweep, SIGKILL);
  int status = 0;
  waitpid(sweep, &status, 0);
  ASSERT_FALSE(fs::exists(dir_ / "again" / "results.csv"));

  // One finished run's scenario changed since (another sweep's folder): its digest differs.
  const fs::path stale = dir_ / "whole" / "runs" / whole.points[1].id / "scenario.toml";
  std::ofstream(stale, std::ios::app) << "# changed\n";
  const SweepResult resumed = RunSweep(spec, Into(dir_ / "again"));
  EXPECT_EQ(resumed.results[0].status, PointResult::Status::kSkipped);
  int ran = 0;
  for (const PointResult& p : resumed.results) ran += p.status == PointResult::Status::kDone;
  EXPECT_GE(ran, 1);
  EXPECT_EQ(ReadFile(dir_ / "again" / "results.csv"), ReadFile(dir_ / "whole" / "results.csv"));
  EXPECT_EQ(ReadFile(dir_ / "again" / "sweep.toml"), ReadFile(dir_ / "whole" / "sweep.toml"));

  const SweepResult rerun = RunSweep(spec, Into(dir_ / "whole"));
  EXPECT_EQ(rerun.results[1].status, PointResult::Status::kDone);  // the stale one flown again
  for (std::size_t k = 0; k < rerun.results.size(); ++k) {
    if (k != 1) {
      EXPECT_EQ(rerun.results[k].status, PointResult::Status::kSkipped) << whole.points[k].id;
    }
  }
}

}  // namespace
}  // namespace uavsim::sweep
