// Faults lose nothing (docs/faults.md): a full disk ends a command with status 1 and a folder
// marked incomplete, never a truncated file under a final name; `kill -9` in the middle of run,
// render, train and compare leaves only what the marker or a temporary name says is incomplete;
// starting again over such a folder says so and what --force does; an --out that cannot be
// written is refused before simulating.
//
// The full disks are real: small tmpfs mounts in a mount namespace of the test's own (unshare),
// which needs no privileges where user namespaces are allowed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"
#include "support/program.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

using testing::kBadInput;
using testing::Mentions;
using testing::ReadFile;
using testing::Result;
using testing::ShellQuote;

// A flight of the paper's long enough to be killed half way: 20 to 30 s here.
const std::vector<std::string> kLongRun = {"run", "--no-render", "--no-report", "--quiet"};
// A short one: 10 minutes of the paper's, under a second.
const std::vector<std::string> kShortRun = {"run",     "--no-render", "--no-report",
                                            "--quiet", "--duration",  "600"};

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

class Faults : public testing::ProgramTest {
 protected:
  /// Whether this machine lets the test mount a tmpfs of its own (a user and mount namespace).
  static bool CanMount() {
    static const bool can =
        std::system("unshare --map-root-user --mount true > /dev/null 2>&1") == 0;
    return can;
  }

  /// Runs the shell `script` in dir_ with a tmpfs of `size` (e.g. "256k", mount options after a
  /// comma) mounted on `where` for it alone.
  Result OnTmpfs(const std::string& where, const std::string& size,
                 const std::string& script) const {
    fs::create_directories(where.front() == '/' ? fs::path(where) : dir_ / where);
    return Shell(
        "unshare --map-root-user --mount sh -c " +
        ShellQuote("mount -t tmpfs -o size=" + size + " tmpfs " + where + " && " + script));
  }

  /// Starts `uavsim args...` in dir_ in the background; returns its pid.
  pid_t Start(const std::vector<std::string>& args) const {
    const Result r = Shell(CommandLine(args) + " > background.log 2>&1 & echo $!");
    return static_cast<pid_t>(std::atol(r.output.c_str()));
  }

  /// Waits (up to five minutes: a sanitized build flies slowly) until `path` exists; false if it
  /// never does.
  static bool AwaitFile(const fs::path& path) {
    for (int k = 0; k < 3000; ++k) {
      if (fs::exists(path)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  /// Whether process `pid` runs (a zombie, dead but not yet reaped by whoever adopted it, does
  /// not).
  static bool Running(pid_t pid) {
    const std::string status = ReadFile("/proc/" + std::to_string(pid) + "/status");
    return !status.empty() && !Mentions(status, "State:\tZ");
  }

  /// kill -9 `pid`, and waits until it is gone.
  static void KillNine(pid_t pid) {
    ::kill(pid, SIGKILL);
    for (int k = 0; k < 100 && Running(pid); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  /// The running processes whose command line holds `part`.
  static int ProcessesNaming(const std::string& part) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::string cmdline = ReadFile(entry.path() / "cmdline");
      for (char& c : cmdline) c = c == '\0' ? ' ' : c;
      count += Mentions(cmdline, part) && Running(static_cast<pid_t>(std::stol(name)));
    }
    return count;
  }

  /// What a folder left by a killed command may hold: the marker, files under temporary names,
  /// and the complete files it had finished.
  void ExpectOnlyCompleteOrMarked(const fs::path& dir) const {
    EXPECT_TRUE(fs::exists(dir / records::kIncompleteMarker)) << dir;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.ends_with(".tmp") || e.path().string().find(".partial") != std::string::npos)
        continue;
      if (e.path().extension() ==
          ".csv") {  // a complete record ends with its last row's line break
        const std::string text = ReadFile(e.path());
        EXPECT_TRUE(!text.empty() && text.back() == '\n') << e.path() << " is truncated";
      }
    }
  }
};

// ---------------------------------------------------------------------------------------------
// A full disk.

TEST_F(Faults, AFullDiskEndsARunWithStatus1AndLeavesTheFolderMarkedIncomplete) {
  if (!CanMount())
    GTEST_SKIP() << "no user and mount namespace here (unshare): no tmpfs of the test's own";
  // 256 KiB: the marker fits, 600 s of telemetry (670 kB) does not.
  const Result r =
      OnTmpfs("disk", "256k",
              CommandLine(With(kShortRun, {"--out", "disk/r"})) +
                  "; echo status $?; ls -A disk/r; echo listed; " +
                  CommandLine(With(kShortRun, {"--out", "disk/r"})) + "; echo status $?");
  EXPECT_TRUE(Mentions(
      r.output, "uavsim: error: cannot write disk/r/telemetry.csv.tmp: No space left on device"))
      << r.output;
  EXPECT_TRUE(Mentions(r.output, "status 1\nINCOMPLETE\nlisted\n")) << "only the marker is left:\n"
                                                                    << r.output;
  EXPECT_TRUE(Mentions(r.output, "disk/r is incomplete: `uavsim run` stopped there")) << r.output;
  // Started again: refused, saying what --force does.
  EXPECT_TRUE(Mentions(r.output, "with --force flies the run again")) << r.output;
  EXPECT_TRUE(r.output.ends_with("status 2\n")) << r.output;
}

TEST_F(Faults, AFullDiskUnderACompleteRunKeepsItsFilesWhole) {
  if (!CanMount())
    GTEST_SKIP() << "no user and mount namespace here (unshare): no tmpfs of the test's own";
  // A minute fits on 512 KiB; an hour does not. The first run's files stay as they were, whole,
  // and the folder is marked.
  const std::vector<std::string> run = {"run",   "--no-render", "--no-report", "--quiet",
                                        "--out", "disk/r",      "--duration"};
  const Result r =
      OnTmpfs("disk", "512k",
              CommandLine(With(run, {"60"})) + " && cp -r disk/r before && " +
                  CommandLine(With(run, {"3600"})) + "; echo status $?; cp -r disk/r after");
  ASSERT_TRUE(Mentions(r.output, "No space left on device")) << r.output;
  EXPECT_TRUE(Mentions(r.output, "status 1")) << r.output;
  // Every file of the first run is there, and the marker besides.
  std::set<std::string> kept = Entries(dir_ / "after");
  EXPECT_EQ(kept.erase(records::kIncompleteMarker), 1u) << "the folder is not marked";
  EXPECT_EQ(kept, Entries(dir_ / "before"));
  for (const auto& e : fs::directory_iterator(dir_ / "after")) {
    const std::string name = e.path().filename().string();
    if (name == records::kIncompleteMarker) continue;
    EXPECT_EQ(ReadFile(e.path()), ReadFile(dir_ / "before" / name))
        << name << " changed or is truncated";
  }
  ExpectOnlyCompleteOrMarked(dir_ / "after");
}

TEST_F(Faults, AFullTemporaryFolderIsAWriteErrorNotATruncatedTelemetry) {
  if (!CanMount())
    GTEST_SKIP() << "no user and mount namespace here (unshare): no tmpfs of the test's own";
  // The run keeps telemetry.csv and towers.csv in temporary files until it ends; with /tmp full
  // they lose rows, and the run must say so rather than copy what is left.
  const Result r = OnTmpfs("/tmp", "64k", CommandLine(With(kShortRun, {"--out", "r"})));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Mentions(
      r.output,
      "cannot keep the records of telemetry.csv in a temporary file: No space left on device"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "r" / records::kTelemetryCsv));
  EXPECT_TRUE(fs::exists(dir_ / "r" / records::kIncompleteMarker));
}

TEST_F(Faults, ADatasetThatDoesNotFitLeavesNoPartialFolder) {
  if (!CanMount())
    GTEST_SKIP() << "no user and mount namespace here (unshare): no tmpfs of the test's own";
  ASSERT_EQ(Uavsim(With(kShortRun, {"--out", "r"})).status, 0);
  const Result r =
      OnTmpfs("disk", "256k",
              CommandLine({"render", "r", "--out", "disk/d", "--test-frames", "20", "--quiet"}) +
                  "; echo status $?; ls -A disk/d; echo listed");
  EXPECT_TRUE(Mentions(r.output, "No space left on device")) << r.output;
  EXPECT_TRUE(Mentions(r.output, "status 1\nINCOMPLETE\nlisted\n"))
      << "the partial dataset is removed:\n"
      << r.output;
  EXPECT_TRUE(Mentions(r.output, "disk/d is incomplete: `uavsim render` stopped there"))
      << r.output;
}

// ---------------------------------------------------------------------------------------------
// An --out that cannot be written: refused before simulating, with status 2.

TEST_F(Faults, AnOutOnAReadOnlyFileSystemIsRefusedBeforeSimulating) {
  if (!CanMount())
    GTEST_SKIP() << "no user and mount namespace here (unshare): no tmpfs of the test's own";
  const Result r = OnTmpfs("ro", "64k,ro", CommandLine(With(kLongRun, {"--out", "ro/r"})));
  EXPECT_EQ(r.status, kBadInput) << r.output;
  EXPECT_TRUE(Mentions(r.output, "--out ro/r: cannot create the folder ro/r")) << r.output;
  EXPECT_TRUE(Mentions(r.output, "Read-only file system")) << r.output;
}

TEST_F(Faults, AFileInTheWayOfOutIsRefused) {
  Write("taken", "a file of the user's\n");
  const Result r = Uavsim(With(kShortRun, {"--out", "taken"}));
  EXPECT_EQ(r.status, kBadInput) << r.output;
  EXPECT_TRUE(Mentions(r.output, "--out taken: a file is in the way")) << r.output;
  EXPECT_EQ(ReadFile(dir_ / "taken"), "a file of the user's\n");
  const Result below = Uavsim(With(kShortRun, {"--out", "taken/r"}));
  EXPECT_EQ(below.status, kBadInput) << below.output;
  EXPECT_TRUE(Mentions(below.output, "--out taken/r: cannot create the folder taken/r"))
      << below.output;
}

TEST_F(Faults, AFolderOfSomethingElseIsNeitherWrittenNorEmptiedByForce) {
  fs::create_directories(dir_ / "papers");
  Write("papers/draft.tex", "\\section{Results}\n");
  for (const bool force : {false, true}) {
    const Result r =
        Uavsim(With(kShortRun, force ? std::vector<std::string>{"--out", "papers", "--force"}
                                     : std::vector<std::string>{"--out", "papers"}));
    EXPECT_EQ(r.status, kBadInput) << r.output;
    EXPECT_TRUE(Mentions(r.output,
                         "--out papers holds files that are not a run folder's (no scenario.toml)"))
        << r.output;
    EXPECT_EQ(Entries(dir_ / "papers"), std::set<std::string>{"draft.tex"});
  }
}

// Bad input is found before anything is written: a command that ends with status 2 takes its
// marker away, and the folder it made.
TEST_F(Faults, BadInputFoundAfterTheClaimLeavesNoMarkerAndNoFolder) {
  ASSERT_EQ(Uavsim(With(kShortRun, {"--out", "r"})).status, 0);
  const Result train = Uavsim({"train", "r"});  // not rendered
  EXPECT_EQ(train.status, kBadInput) << train.output;
  EXPECT_FALSE(fs::exists(dir_ / "r" / records::kIncompleteMarker));
  Write("r/contents.csv", "content,uav\n1\n");
  const Result render = Uavsim({"render", "r", "--out", "elsewhere"});
  EXPECT_EQ(render.status, kBadInput) << render.output;
  EXPECT_TRUE(Mentions(render.output, "contents.csv")) << render.output;
  EXPECT_FALSE(fs::exists(dir_ / "elsewhere")) << "the folder made for the dataset is left";
}

// ---------------------------------------------------------------------------------------------
// kill -9 half way, then starting again.

TEST_F(Faults, AKilledRunIsRefusedUntilForceFliesItAgain) {
  const pid_t run = Start(With(kLongRun, {"--out", "r"}));
  ASSERT_TRUE(AwaitFile(dir_ / "r" / records::kIncompleteMarker))
      << ReadFile(dir_ / "background.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  KillNine(run);
  ExpectOnlyCompleteOrMarked(dir_ / "r");
  EXPECT_FALSE(fs::exists(dir_ / "r" / records::kSummaryJson))
      << "killed before its end, yet summary.json";

  const Result again = Uavsim(With(kShortRun, {"--out", "r"}));
  EXPECT_EQ(again.status, kBadInput) << again.output;
  EXPECT_TRUE(
      Mentions(again.output, "r is incomplete: `uavsim run` stopped there before it finished"))
      << again.output;
  EXPECT_TRUE(Mentions(again.output, "with --force flies the run again")) << again.output;
  // What reads a run refuses it too, even with --force.
  for (const std::vector<std::string>& reader : {std::vector<std::string>{"render", "r"},
                                                 {"render", "r", "--force"},
                                                 {"train", "r"},
                                                 {"export", "r"}}) {
    const Result r = Uavsim(reader);
    EXPECT_EQ(r.status, kBadInput) << reader.front() << ": " << r.output;
    EXPECT_TRUE(Mentions(r.output, "`uavsim run` command with --force"))
        << reader.front() << ": " << r.output;
  }
  EXPECT_TRUE(fs::exists(dir_ / "r" / records::kIncompleteMarker))
      << "a refusal took the marker away";

  const Result forced = Uavsim(With(kShortRun, {"--out", "r", "--force"}));
  ASSERT_EQ(forced.status, 0) << forced.output;
  EXPECT_FALSE(fs::exists(dir_ / "r" / records::kIncompleteMarker));
  EXPECT_TRUE(fs::exists(dir_ / "r" / records::kSummaryJson));
  EXPECT_EQ(Uavsim({"export", "r"}).status, 0);
}

TEST_F(Faults, AKilledRenderKeepsTheDatasetBeforeItAndIsRefusedUntilForce) {
  ASSERT_EQ(Uavsim(With(kShortRun, {"--out", "r"})).status, 0);
  ASSERT_EQ(Uavsim({"render", "r", "--test-frames", "3", "--quiet"}).status, 0);
  const std::string manifest =
      ReadFile(dir_ / "r" / records::kDatasetDir / records::kManifestJsonl);
  ASSERT_FALSE(manifest.empty());

  const pid_t render = Start({"render", "r", "--test-frames", "300", "--quiet"});
  ASSERT_TRUE(AwaitFile(dir_ / "r" / "dataset.partial" / "test"))
      << ReadFile(dir_ / "background.log");
  KillNine(render);
  ExpectOnlyCompleteOrMarked(dir_ / "r");
  EXPECT_EQ(records::IncompleteBy(dir_ / "r"), "render");
  EXPECT_EQ(ReadFile(dir_ / "r" / records::kDatasetDir / records::kManifestJsonl), manifest)
      << "the dataset rendered before was touched";

  const Result again = Uavsim({"render", "r", "--test-frames", "3", "--quiet"});
  EXPECT_EQ(again.status, kBadInput) << again.output;
  EXPECT_TRUE(Mentions(again.output, "`uavsim render` stopped there")) << again.output;
  EXPECT_TRUE(Mentions(again.output, "with --force renders the dataset again")) << again.output;
  const Result train = Uavsim({"train", "r", "--epochs", "1"});
  EXPECT_EQ(train.status, kBadInput) << train.output;

  const Result forced = Uavsim({"render", "r", "--test-frames", "3", "--quiet", "--force"});
  ASSERT_EQ(forced.status, 0) << forced.output;
  EXPECT_EQ(Entries(dir_ / "r").count(records::kIncompleteMarker), 0u);
  EXPECT_EQ(Entries(dir_ / "r").count("dataset.partial"), 0u);
  EXPECT_EQ(ReadFile(dir_ / "r" / records::kDatasetDir / records::kManifestJsonl), manifest)
      << "the same dataset again";
}

TEST_F(Faults, AKilledTrainingIsRefusedUntilForce) {
  // 15 minutes: the towers have frames (40, 40, 20, 20 and 40), whose 1,000 epochs take minutes.
  ASSERT_EQ(
      Uavsim({"run", "--no-render", "--no-report", "--quiet", "--duration", "900", "--out", "r"})
          .status,
      0);
  ASSERT_EQ(Uavsim({"render", "r", "--test-frames", "3", "--quiet"}).status, 0);
  const pid_t train = Start({"train", "r", "--epochs", "1000", "--threads", "1", "--quiet"});
  ASSERT_TRUE(AwaitFile(dir_ / "r" / records::kIncompleteMarker))
      << ReadFile(dir_ / "background.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  KillNine(train);
  EXPECT_EQ(records::IncompleteBy(dir_ / "r"), "train");
  EXPECT_FALSE(fs::exists(dir_ / "r" / "training.json"));

  const Result again = Uavsim({"train", "r", "--epochs", "1", "--threads", "1", "--quiet"});
  EXPECT_EQ(again.status, kBadInput) << again.output;
  EXPECT_TRUE(Mentions(again.output, "`uavsim train` stopped there")) << again.output;
  EXPECT_TRUE(Mentions(again.output, "with --force trains again")) << again.output;

  const Result forced =
      Uavsim({"train", "r", "--epochs", "1", "--threads", "1", "--quiet", "--force"});
  ASSERT_EQ(forced.status, 0) << forced.output;
  EXPECT_TRUE(fs::exists(dir_ / "r" / "training.json"));
  EXPECT_FALSE(fs::exists(dir_ / "r" / records::kIncompleteMarker));
}

TEST_F(Faults, AKilledComparisonTakesItsRunsWithItAndGoesOnWhereItStopped) {
  // Two policies x two seeds of 20 simulated minutes, one run at a time.
  const std::vector<std::string> compare = {
      "compare",    "--no-train",       "--duration", "1200", "--seeds", "2",
      "--policies", "proposed,nearest", "--jobs",     "1",    "--out",   "killed-compare"};
  const pid_t parent = Start(compare);
  ASSERT_TRUE(AwaitFile(dir_ / "killed-compare" / "runs" / "proposed-s1" / records::kSummaryJson))
      << ReadFile(dir_ / "background.log");
  ASSERT_TRUE(
      AwaitFile(dir_ / "killed-compare" / "runs" / "proposed-s2" / records::kIncompleteMarker))
      << ReadFile(dir_ / "background.log");
  KillNine(parent);
  // The run it had started dies with it (its process is told to, docs/faults.md).
  for (int k = 0; k < 50 && ProcessesNaming("killed-compare/runs/") > 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(ProcessesNaming("killed-compare/runs/"), 0) << "a run of the killed comparison goes on";
  EXPECT_EQ(records::IncompleteBy(dir_ / "killed-compare"), "compare");
  EXPECT_EQ(records::IncompleteBy(dir_ / "killed-compare" / "runs" / "proposed-s2"), "run");

  const Result again = Uavsim(compare);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_TRUE(Mentions(
      again.output,
      "killed-compare is incomplete (`uavsim compare` stopped there before it finished): going on"))
      << again.output;
  const std::string timings = ReadFile(dir_ / "killed-compare" / "timings.csv");
  EXPECT_TRUE(Mentions(timings, "proposed-s1,skipped,")) << timings;
  EXPECT_TRUE(Mentions(timings, "proposed-s2,ran,")) << timings;
  EXPECT_FALSE(fs::exists(dir_ / "killed-compare" / records::kIncompleteMarker));

  const Result afresh = Uavsim(With(compare, {"--force"}));
  ASSERT_EQ(afresh.status, 0) << afresh.output;
  EXPECT_TRUE(Mentions(ReadFile(dir_ / "killed-compare" / "timings.csv"), "proposed-s1,ran,"))
      << "--force kept a run";
}

}  // namespace
}  // namespace uavsim::engine
