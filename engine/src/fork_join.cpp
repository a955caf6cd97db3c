#include "uavsim/engine/fork_join.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace uavsim::engine {
namespace {

// A helper polls this long for the next loop before it blocks in the kernel. A physics step's
// serial stretches between loops last 0.1 to 0.5 ms at 1,000 UAVs; waking a blocked thread takes
// tens of microseconds, which the caller would spend alone on the loop.
constexpr auto kPollFor = std::chrono::microseconds(2000);
// Polls that spin on the core before a waiting thread yields it between polls (about 10 us): on
// a busy machine the core then goes to whatever else is runnable, often the other thread of the
// loop.
constexpr int kSpinPolls = 256;
constexpr std::uint32_t kMaxRanges = 0xffff;
// Sharing::kWherePays: after a first window to warm the caches up, windows of this many loops are
// timed shared, alone, shared and alone (other processes come and go), and the faster way is kept
// for kKeptWindows windows before the next four are timed. At 1,000 UAVs a window is about 170
// steps, a tenth of a second; timing the slower way costs at most a tenth of the difference.
constexpr int kWindowLoops = 1024;
constexpr int kTimedWindows = 4;
constexpr int kKeptWindows = 16;

std::uint32_t Generation(std::uint64_t s) { return static_cast<std::uint32_t>(s >> 32); }
std::uint32_t Front(std::uint64_t s) { return static_cast<std::uint32_t>(s >> 16) & 0xffff; }
std::uint32_t Back(std::uint64_t s) { return static_cast<std::uint32_t>(s) & 0xffff; }

void Pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

/// Spins, then yields the core, between polls of `done`.
template <class Done>
void PollUntil(const Done& done) {
  for (int polls = 1; !done(); ++polls) {
    if (polls < kSpinPolls) {
      Pause();
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace

ForkJoin::ForkJoin(int threads, Sharing sharing) : sharing_(sharing) {
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this] { Help(); });
}

ForkJoin::~ForkJoin() {
  stop_.store(true);
  state_.fetch_add(std::uint64_t{1} << 32);  // wakes helpers waiting for a new generation
  state_.notify_all();
  for (std::thread& h : helpers_) h.join();
}

void ForkJoin::Run(int n, int grain, Call call, const void* body) {
  if (n <= 0) return;
  grain = std::max(grain, 1);
  if (sharing_ == Sharing::kWherePays && !helpers_.empty()) Account();
  if (helpers_.empty() || n <= grain || !share_) {
    call(body, 0, n);
    return;
  }
  // Ranges no smaller than `grain`, and few enough to count in 16 bits.
  range_ = std::max(grain, static_cast<int>((static_cast<std::int64_t>(n) + kMaxRanges - 1) / kMaxRanges));
  const auto ranges = static_cast<std::uint32_t>((n + range_ - 1) / range_);
  call_ = call;
  body_ = body;
  n_ = n;
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t generation = ++generation_;
  state_.store((std::uint64_t{generation} << 32) | ranges);
  if (sleeping_.load() > 0) state_.notify_all();
  Work(generation, /*from_back=*/false);
  // A helper may still hold a range, and may have lost its core to another process.
  PollUntil([&] { return done_.load(std::memory_order_acquire) == static_cast<int>(ranges); });
}

void ForkJoin::Account() {
  if (loops_in_window_++ == 0) {
    window_start_ = Clock::now();
    return;
  }
  if (loops_in_window_ <= kWindowLoops) return;
  const Clock::duration window = Clock::now() - window_start_;
  loops_in_window_ = 0;
  ++windows_;
  switch (phase_) {
    case Phase::kWarmUp:
      phase_ = Phase::kTime;
      windows_ = 0;
      timed_[0] = timed_[1] = Clock::duration::zero();
      break;
    case Phase::kTime:
      timed_[share_ ? 1 : 0] += window;
      share_ = !share_;
      if (windows_ == kTimedWindows) {
        share_ = timed_[1] < timed_[0];
        phase_ = Phase::kKeep;
        windows_ = 0;
      }
      break;
    case Phase::kKeep:
      if (windows_ == kKeptWindows) {
        share_ = true;
        phase_ = Phase::kTime;
        windows_ = 0;
        timed_[0] = timed_[1] = Clock::duration::zero();
      }
      break;
  }
}

void ForkJoin::Work(std::uint32_t generation, bool from_back) {
  std::uint64_t s = state_.load(std::memory_order_acquire);
  for (;;) {
    if (Generation(s) != generation || Front(s) >= Back(s)) return;
    const std::uint64_t claimed = from_back ? s - 1 : s + (std::uint64_t{1} << 16);
    if (!state_.compare_exchange_weak(s, claimed, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    const int begin = static_cast<int>(from_back ? Back(s) - 1 : Front(s)) * range_;
    call_(body_, begin, std::min(begin + range_, n_));
    done_.fetch_add(1, std::memory_order_release);
    s = state_.load(std::memory_order_acquire);
  }
}

void ForkJoin::Help() {
  std::uint32_t seen = 0;
  for (;;) {
    const auto polling_since = Clock::now();
    std::uint64_t s = state_.load(std::memory_order_acquire);
    int polls = 0;
    PollUntil([&] {
      s = state_.load(std::memory_order_acquire);
      return Generation(s) != seen || (++polls % 64 == 0 && Clock::now() - polling_since > kPollFor);
    });
    if (Generation(s) == seen) {
      // Announced before the last look, so that Run either sees a sleeper or this look sees its
      // loop (both sequentially consistent).
      sleeping_.fetch_add(1);
      s = state_.load();
      if (Generation(s) == seen) state_.wait(s);
      sleeping_.fetch_sub(1);
      continue;
    }
    if (stop_.load()) return;
    seen = Generation(s);
    Work(seen, /*from_back=*/true);
  }
}

}  // namespace uavsim::engine
