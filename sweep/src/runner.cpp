#include "runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "uavsim/engine/data_dir.h"
#include "uavsim/records/run_folder.h"
#include "uavsim/records/writing.h"
#include "uavsim/sweep/sweep.h"

extern char** environ;

namespace uavsim::sweep {
namespace {

namespace fs = std::filesystem;

/// summary.json's fields that differ between two runs of one point: the wall clock's.
constexpr const char* kWallClockFields[] = {"wall_time_s", "realtime_factor"};
/// summary.json's fields results.csv has columns of its own for.
constexpr const char* kNamedFields[] = {"scenario", "seed", "policy"};

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

/// The last line of the messages a failed run left, or how it ended.
std::string FailureOf(const fs::path& log, int status) {
  std::string last;
  std::istringstream lines(ReadText(log));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) last = line;
  }
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) +
           (last.empty() ? "" : ": " + last);
  return last.empty() ? "exit status " + std::to_string(WEXITSTATUS(status)) : last;
}

/// The scalars of a JSON object, in its order, but those named in `skip`.
std::vector<std::pair<std::string, std::string>> Scalars(const nlohmann::ordered_json& object,
                                                         const std::vector<std::string>& skip) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [key, value] : object.items()) {
    if (value.is_structured() || std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    out.emplace_back(key, value.is_string() ? value.get<std::string>() : value.dump());
  }
  return out;
}

}  // namespace

Runner::Runner(const SweepSpec& spec, const SweepOptions& options,
               const std::function<void(const SweepProgress&)>& progress)
    : spec_(spec),
      options_(options),
      progress_(progress),
      program_(options.program.empty() ? engine::RunningProgram() : options.program),
      jobs_(options.jobs > 0 ? options.jobs
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()))),
      points_(Points(spec)),
      results_(points_.size()),
      ended_(points_.size(), false) {}

fs::path Runner::RunDir(std::size_t k) const {
  return options_.out_dir / "runs" / points_[k].id;
}
fs::path Runner::Log(std::size_t k) const {
  return options_.out_dir / "logs" / (points_[k].id + ".txt");
}

void Runner::Begin() {
  fs::create_directories(options_.out_dir / "runs");
  records::WriteTextAtomically(options_.out_dir / "sweep.toml", ResolvedSweepToml(spec_));
}

bool Runner::Finished(std::size_t k, const std::string& resolved) const {
  const fs::path dir = RunDir(k);
  std::error_code error;
  if (!fs::is_regular_file(dir / records::kSummaryJson, error)) return false;
  if (records::IncompleteBy(dir)) return false;  // a run, render or training that stopped half way
  if (spec_.train && !fs::is_regular_file(dir / "training.json", error)) return false;
  if (spec_.render &&
      !fs::is_regular_file(dir / records::kDatasetDir / records::kManifestJsonl, error))
    return false;
  return ReadText(dir / records::kScenarioToml) == resolved;
}

bool Runner::Prepare(std::size_t k) {
  std::string resolved;
  try {
    resolved = engine::LoadScenarioArgument(spec_.scenario, points_[k].overrides).resolved_toml;
  } catch (const engine::ScenarioError& e) {
    Record(k, {PointResult::Status::kFailed, e.what(), 0.0});
    return false;
  }
  if (Finished(k, resolved)) {
    Record(k, {PointResult::Status::kSkipped, "", 0.0});
    return false;
  }
  fs::remove_all(RunDir(k));  // what an interrupted or older run left
  return true;
}

std::vector<std::string> Runner::Arguments(const Job& job) const {
  const fs::path dir = RunDir(job.point);
  std::vector<std::string> args;
  if (job.stage == 1) {
    args = {program_.string(), "train", dir.string(), "--quiet",
            "--threads", std::to_string(options_.train_threads)};
    args.insert(args.end(), options_.train_args.begin(), options_.train_args.end());
    return args;
  }
  args = {program_.string(), "run", spec_.scenario, "--out", dir.string(), "--no-report", "--quiet"};
  args.insert(args.end(), options_.run_args.begin(), options_.run_args.end());
  if (!spec_.render) args.push_back("--no-render");
  if (spec_.duration_s) {
    std::ostringstream d;
    d.precision(17);
    d << *spec_.duration_s;
    args.insert(args.end(), {"--duration", d.str()});
  }
  for (const engine::ScenarioOverride& o : points_[job.point].overrides) {
    args.insert(args.end(), {"--set", o.key + "=" + o.value});
  }
  return args;
}

void Runner::Launch(std::size_t k) {
  Spawn({k, 0, Clock::now()});
}

void Runner::Spawn(const Job& job) {
  fs::create_directories(Log(job.point).parent_path());
  std::vector<std::string> args = Arguments(job);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = Log(job.point).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(
      &actions, 1, log.c_str(), O_WRONLY | O_CREAT | (job.stage == 0 ? O_TRUNC : O_APPEND), 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // The run dies with this process (FollowParentSweep).
  std::string parent = std::string(kSweepParentVariable) + "=" + std::to_string(getpid());
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) env.push_back(*e);
  env.push_back(parent.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    Record(job.point, {PointResult::Status::kFailed,
                       "cannot start " + args[0] + " (" + std::strerror(spawned) + ")", 0.0});
    return;
  }
  running_[pid] = job;
}

long Runner::Reap(bool block) {
  while (!running_.empty()) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, block ? 0 : WNOHANG);
    if (pid <= 0) return -1;
    const auto job = running_.find(pid);
    if (job == running_.end()) continue;  // not a run of ours
    const Job ended = job->second;
    running_.erase(job);
    if (Ended(ended, status)) return static_cast<long>(ended.point);
  }
  return -1;
}

bool Runner::Ended(const Job& job, int status) {
  PointResult result = results_[job.point];
  result.wall_s += std::chrono::duration<double>(Clock::now() - job.started).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    result.status = PointResult::Status::kFailed;
    result.error = (job.stage == 1 ? "training: " : "") + FailureOf(Log(job.point), status);
    Record(job.point, result);
    return true;
  }
  if (job.stage == 0 && spec_.train) {
    results_[job.point].wall_s = result.wall_s;
    Spawn({job.point, 1, Clock::now()});
    return ended_[job.point];  // true only if the training could not start
  }
  result.status = PointResult::Status::kDone;
  std::error_code error;
  fs::remove(Log(job.point), error);
  Record(job.point, result);
  return true;
}

PointResult Runner::Fly(std::size_t k) {
  Launch(k);
  while (!ended_[k] && Reap(true) >= 0) {
  }
  return results_[k];
}

void Runner::Record(std::size_t k, const PointResult& result) {
  results_[k] = result;
  ended_[k] = true;
  ++(result.status == PointResult::Status::kFailed ? failed_ : finished_);
  if (result.status == PointResult::Status::kDone) {
    ran_s_ += result.wall_s;
    ++ran_;
  }
}

void Runner::Report(std::size_t handed) const {
  if (!progress_) return;
  SweepProgress p;
  p.done = finished_;
  p.failed = failed_;
  p.running = static_cast<int>(handed) - finished_ - failed_;
  p.left = static_cast<int>(points_.size() - handed);
  p.elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
  const int lanes = std::max(1, std::max(jobs_, running() + remote_));
  if (ran_ > 0) p.to_go_s = ran_s_ / ran_ * (p.left + p.running) / lanes;
  progress_(p);
}

SweepResult Runner::Finish() const {
  records::WriteTextAtomically(options_.out_dir / "results.csv",
                              ResultsCsv(spec_, points_, results_, options_.out_dir));
  std::string timings = "point,status,wall_s\n";
  for (std::size_t k = 0; k < points_.size(); ++k) {
    static constexpr const char* kStatus[] = {"ran", "skipped", "failed"};
    std::ostringstream row;
    row << points_[k].id << "," << kStatus[static_cast<int>(results_[k].status)] << ","
        << results_[k].wall_s << "\n";
    timings += row.str();
  }
  records::WriteTextAtomically(options_.out_dir / "timings.csv", timings);
  return {points_, results_, std::chrono::duration<double>(Clock::now() - start_).count()};
}

void FollowParentSweep() {
  const char* parent = std::getenv(kSweepParentVariable);
  if (parent == nullptr) return;
  const pid_t sweep = static_cast<pid_t>(std::atol(parent));
  unsetenv(kSweepParentVariable);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != sweep) std::raise(SIGKILL);  // the sweep ended before this could follow it
}

SweepResult RunSweep(const SweepSpec& spec, const SweepOptions& options,
                     const std::function<void(const SweepProgress&)>& progress) {
  if (UnderMpi()) return RunSweepUnderMpi(spec, options, progress);
  Runner runner(spec, options, progress);
  runner.Begin();
  std::size_t next = 0;
  while (next < runner.size() || runner.running() > 0) {
    while (runner.running() < runner.jobs() && next < runner.size()) {
      const std::size_t k = next++;
      if (runner.Prepare(k)) runner.Launch(k);
    }
    runner.Report(next);  // at the start, and each time a run has ended and the next begun
    runner.Reap(true);
  }
  runner.Report(next);
  return runner.Finish();
}

std::string ResultsCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                       const std::vector<PointResult>& results, const fs::path& out_dir) {
  std::vector<std::string> skip(std::begin(kWallClockFields), std::end(kWallClockFields));
  skip.insert(skip.end(), std::begin(kNamedFields), std::end(kNamedFields));
  // Every row's figures, then the columns: the union of their names, in the order first met.
  std::vector<std::vector<std::pair<std::string, std::string>>> figures(points.size());
  std::vector<std::string> columns;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (results[k].status == PointResult::Status::kFailed) continue;
    const fs::path dir = out_dir / "runs" / points[k].id;
    figures[k] =
        Scalars(nlohmann::ordered_json::parse(ReadText(dir / records::kSummaryJson)), skip);
    if (spec.train) {
      for (auto& [key, value] :
           Scalars(nlohmann::ordered_json::parse(ReadText(dir / "training.json")), {})) {
        figures[k].emplace_back("training." + key, value);
      }
    }
    for (const auto& [key, value] : figures[k]) {
      if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
    }
  }
  std::string csv = "point,policy,seed";
  for (const GridAxis& axis : spec.grid) csv += "," + CsvField(axis.key);
  csv += ",status,error";
  for (const std::string& c : columns) csv += "," + CsvField(c);
  csv += "\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const SweepPoint& p = points[k];
    csv += p.id + "," + CsvField(p.policy) + "," + std::to_string(p.seed);
    for (const std::string& v : p.grid_values) csv += "," + CsvField(v);
    const bool failed = results[k].status == PointResult::Status::kFailed;
    csv += std::string(failed ? ",failed," : ",ok,") + CsvField(results[k].error);
    for (const std::string& c : columns) {
      const auto found = std::find_if(figures[k].begin(), figures[k].end(),
                                      [&](const auto& f) { return f.first == c; });
      csv += "," + (found == figures[k].end() ? std::string() : CsvField(found->second));
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace uavsim::sweep
