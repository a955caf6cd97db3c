// The sweep's runner: each point's checks and its run (a process of the program, then its training
// when the sweep trains), whoever hands the points out: RunSweep's loop on one machine, or the
// ranks of an MPI job (mpi_sweep.cpp).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "uavsim/sweep/sweep.h"

namespace uavsim::sweep {

class Runner {
 public:
  Runner(const SweepSpec& spec, const SweepOptions& options,
         const std::function<void(const SweepProgress&)>& progress);

  std::size_t size() const { return points_.size(); }
  int jobs() const { return jobs_; }
  /// Runs of this process under way.
  int running() const { return static_cast<int>(running_.size()); }

  /// Writes sweep.toml and makes the folders: once, before any point (rank 0's).
  void Begin();
  /// Whether point k must fly: false when it is recorded already, skipped (finished before, of the
  /// same scenario) or failed (its scenario refused). Clears what an unfinished run left.
  bool Prepare(std::size_t k);
  /// Starts point k's run in a process of its own.
  void Launch(std::size_t k);
  /// Waits for one run of this process to end (or, without `block`, takes one that has); starts
  /// the point's training after its run when the sweep trains. Returns the point whose work
  /// ended, or -1 when none did.
  long Reap(bool block);
  /// Point k flown here to its end (Launch, then Reap until it is done): a worker rank's.
  PointResult Fly(std::size_t k);
  /// A point's result from elsewhere (a worker rank's), and one more of them under way or not.
  void Record(std::size_t k, const PointResult& result);
  void AddRemote(int change) { remote_ += change; }
  const PointResult& result(std::size_t k) const { return results_[k]; }

  /// The progress line's figures, to `progress`; `handed` points have been given out so far.
  void Report(std::size_t handed) const;
  /// Writes results.csv and timings.csv; the sweep's result.
  SweepResult Finish() const;

 private:
  using Clock = std::chrono::steady_clock;
  /// A point's work under way: its run (stage 0), then its training (stage 1).
  struct Job {
    std::size_t point = 0;
    int stage = 0;
    Clock::time_point started;
  };

  std::filesystem::path RunDir(std::size_t k) const;
  std::filesystem::path Log(std::size_t k) const;
  bool Finished(std::size_t k, const std::string& resolved) const;
  std::vector<std::string> Arguments(const Job& job) const;
  void Spawn(const Job& job);
  /// Point k's work ended with the wait status `status`: its next stage, or its result.
  bool Ended(const Job& job, int status);

  const SweepSpec& spec_;
  const SweepOptions& options_;
  const std::function<void(const SweepProgress&)>& progress_;
  const std::filesystem::path program_;
  const int jobs_;
  const Clock::time_point start_ = Clock::now();
  std::vector<SweepPoint> points_;
  std::vector<PointResult> results_;
  std::vector<bool> ended_;
  std::map<pid_t, Job> running_;
  int remote_ = 0;    ///< points under way on other ranks
  int finished_ = 0;  ///< points ended done or skipped
  int failed_ = 0;    ///< points ended failed
  double ran_s_ = 0.0;
  int ran_ = 0;
};

}  // namespace uavsim::sweep
