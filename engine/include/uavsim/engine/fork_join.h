// Loops whose iterations are independent, split over the calling thread and a few helper threads
// that stay alive between loops (docs/model.md section 7, "Cost at scale"). Physics steps run
// several such loops 240 times a simulated second, so starting threads per loop, or waking them
// through the kernel every time, would cost more than the loops.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

namespace uavsim::engine {

class ForkJoin {
 public:
  enum class Sharing {
    kAlways,     ///< every loop longer than its grain is shared with the helpers
    kWherePays,  ///< loops are shared while that makes the caller's run faster (see For)
  };

  /// `threads` in all, the caller's included: threads - 1 helpers are started (none for 1).
  explicit ForkJoin(int threads, Sharing sharing = Sharing::kAlways);
  ~ForkJoin();
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  /// Calls body(begin, end) on disjoint ranges that cover [0, n), each of at most `grain`
  /// indices (one call for all of them when the loop is not shared), and returns once every range
  /// is done. Ranges are claimed one at a time, the caller's from the front and the helpers' from
  /// the back, so a helper that is descheduled or still waking delays the loop by at most the
  /// range it holds, and from loop to loop an index tends to stay on the core whose cache holds
  /// its data. `body` must not throw. Which thread runs which range varies from call to call: the
  /// iterations must not depend on each other.
  ///
  /// Sharing costs the caller more than the loops' time: data written on a helper's core is
  /// fetched from there by whatever the caller does next. With Sharing::kWherePays the caller
  /// times windows of loops, together with everything it does between them, shared and alone in
  /// turn, keeps the faster way for the next windows, and times both again.
  template <class Body>
  void For(int n, int grain, const Body& body) {
    Run(n, grain, [](const void* b, int begin, int end) { (*static_cast<const Body*>(b))(begin, end); }, &body);
  }

 private:
  using Call = void (*)(const void* body, int begin, int end);
  using Clock = std::chrono::steady_clock;

  void Run(int n, int grain, Call call, const void* body);
  /// With Sharing::kWherePays: counts a loop, and at the end of a window times it and decides.
  void Account();
  /// Runs ranges of loop `generation` until none is left unclaimed, from the front or the back.
  void Work(std::uint32_t generation, bool from_back);
  void Help();

  // The loop being run. Written before `state_` announces it; read only by a thread that holds one
  // of its ranges, so never while the next loop is being written.
  Call call_ = nullptr;
  const void* body_ = nullptr;
  int n_ = 0;
  int range_ = 1;
  // generation (32 bits) | first unclaimed range (16) | one past the last (16): one word, so a
  // claim succeeds only while its loop is the current one.
  std::atomic<std::uint64_t> state_{0};
  std::atomic<int> done_{0};      // ranges of the current loop finished
  std::atomic<int> sleeping_{0};  // helpers blocked in state_.wait
  std::atomic<bool> stop_{false};
  std::uint32_t generation_ = 0;  // the caller's count of shared loops

  // The caller's timing for Sharing::kWherePays.
  enum class Phase { kWarmUp, kTime, kKeep };
  Sharing sharing_;
  bool share_ = true;  // whether loops are shared now
  Phase phase_ = Phase::kWarmUp;
  int loops_in_window_ = 0;
  int windows_ = 0;  // windows in this phase
  Clock::time_point window_start_;
  Clock::duration timed_[2] = {};  // this phase's windows alone, shared

  std::vector<std::thread> helpers_;
};

}  // namespace uavsim::engine
