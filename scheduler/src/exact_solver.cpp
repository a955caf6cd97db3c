// Exact one-step optimum by branch and bound. docs/scheduler.md derives the bounds.
//
// Depth d decides candidate order_[d] (by optimistic value, largest first): not scheduled, or one
// of its feasible towers with a free panel. A node's upper bound is the smaller of
//   (1) data_weight * DataBound + soc_weight * (soc so far + idle soc of the rest + the k largest
//       soc gains of the rest), k = min(free panels, candidates left): every remaining candidate
//       ends idle or charging, and at most k of them charge;
//   (2) data_weight * data_scale * (S so far) + soc_weight * (soc so far + idle soc of the rest)
//       + the k largest optimistic values of the rest: R_data <= data_scale * S' (J <= 1, or
//       sigma >= 0), which makes the whole objective a sum over the candidates that charge;
// where DataBound maximizes R_data over a water-filling relaxation: at most R_max frames more
// (the k largest buffers left), poured into the towers that still have a free panel, lowest
// first, which gives the least sum of squares for each total. Children are searched best bound
// first and cut when their bound cannot beat the incumbent by more than kPruneSlack.
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "matching_problem.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

// A subtree is cut when its bound exceeds the incumbent by less than this, relative. It absorbs
// the rounding of the bounds (a few ulp, 1e-16 relative each) so that rounding can never cut the
// optimum, at the price of calling a matching within 1e-14 of the optimum optimal.
constexpr double kPruneSlack = 1e-14;
// The paper form's bound lowers the relaxed variance by this, relative to the mean square, before
// the square root: var = Q / N - S^2 / N^2 cancels, and a lower bound of sigma must stay one.
constexpr double kVarianceSafety = 1e-12;

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

// Sums of the k largest of `values[from..]` for k = 0..size - from, for every `from`.
std::vector<std::vector<double>> SuffixTopSums(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::vector<double>> table(n + 1);
  for (std::size_t from = 0; from <= n; ++from) {
    std::vector<double> rest(values.begin() + static_cast<std::ptrdiff_t>(from), values.end());
    std::sort(rest.begin(), rest.end(), std::greater<>());
    table[from].assign(1, 0.0);
    for (double v : rest) table[from].push_back(table[from].back() + v);
  }
  return table;
}

struct Incumbent {
  double value = kMinusInfinity;
  std::vector<int> tower_of;  // per candidate
};

struct WorseFirst {
  bool operator()(const Incumbent& a, const Incumbent& b) const { return a.value > b.value; }
};

class BranchAndBound {
 public:
  BranchAndBound(const MatchingProblem& problem, int count)
      : p_(problem),
        count_(count),
        order_(problem.CandidatesByValue()),
        frames_(problem.tower_frames),
        free_(problem.panels),
        tower_of_(problem.candidates(), -1),
        children_(problem.candidates()) {
    const int c = p_.candidates();
    std::vector<double> gains(c);
    std::vector<double> buffers(c);
    std::vector<double> joint(c);
    idle_suffix_.assign(c + 1, 0.0);
    for (int d = c - 1; d >= 0; --d) {
      const int r = order_[d];
      gains[d] = p_.best_gain(r);
      buffers[d] = p_.buffer[r];
      joint[d] = p_.optimistic_value(r);
      idle_suffix_[d] = idle_suffix_[d + 1] + p_.idle_soc[r];
    }
    top_gain_ = SuffixTopSums(gains);
    top_buffer_ = SuffixTopSums(buffers);
    top_joint_ = SuffixTopSums(joint);
    for (int f : free_) free_total_ += f;
    for (double d : frames_) {
      sum_ += d;
      sum_sq_ += d * d;
    }
    free_frames_.reserve(frames_.size());
  }

  // A known matching to start from (an incumbent for count 1).
  void Seed(const std::vector<int>& tower_of) {
    Offer(EvaluateMatching(p_, tower_of), tower_of);
  }

  // The best matchings found, best first.
  std::vector<Incumbent> Run() {
    Branch(0);
    std::vector<Incumbent> best;
    while (!best_.empty()) {
      best.push_back(best_.top());
      best_.pop();
    }
    std::reverse(best.begin(), best.end());
    return best;
  }

 private:
  struct Child {
    double bound = 0.0;
    int tower = -1;  // -1: not scheduled
  };

  double Threshold() const {
    if (static_cast<int>(best_.size()) < count_) return kMinusInfinity;
    const double worst = best_.top().value;
    return worst + kPruneSlack * std::abs(worst);
  }

  void Offer(double value, const std::vector<int>& tower_of) {
    if (static_cast<int>(best_.size()) < count_) {
      best_.push({value, tower_of});
    } else if (value > Threshold()) {
      best_.pop();
      best_.push({value, tower_of});
    }
  }

  void Assign(int r, int tower) {
    tower_of_[r] = tower;
    if (tower < 0) {
      soc_ += p_.idle_soc[r];
      return;
    }
    const double b = p_.buffer[r];
    soc_ += p_.pair_soc[static_cast<std::size_t>(r) * p_.towers() + tower];
    sum_sq_ += (2.0 * frames_[tower] + b) * b;
    frames_[tower] += b;
    sum_ += b;
    --free_[tower];
    --free_total_;
  }

  void Branch(int depth) {
    const int r = order_[depth];
    const bool last = depth + 1 == p_.candidates();
    std::vector<Child>& children = children_[depth];
    children.clear();
    // Assign is undone by restoring what it changed, not by subtracting: no rounding drift.
    const double saved_sum = sum_;
    const double saved_sum_sq = sum_sq_;
    const double saved_soc = soc_;
    const auto restore = [&](int tower, double saved_frames) {
      tower_of_[r] = -1;
      sum_ = saved_sum;
      sum_sq_ = saved_sum_sq;
      soc_ = saved_soc;
      if (tower < 0) return;
      frames_[tower] = saved_frames;
      ++free_[tower];
      ++free_total_;
    };
    // -1 (not scheduled) first, then the feasible towers by index: ties keep this order.
    for (int k = p_.option_begin[r] - 1; k < p_.option_begin[r + 1]; ++k) {
      const int tower = k < p_.option_begin[r] ? -1 : p_.options[k].tower;
      if (tower >= 0 && free_[tower] == 0) continue;
      const double saved_frames = tower >= 0 ? frames_[tower] : 0.0;
      Assign(r, tower);
      if (last) {
        Offer(p_.Objective(frames_, soc_), tower_of_);
      } else {
        children.push_back({Bound(depth + 1), tower});
      }
      restore(tower, saved_frames);
    }
    if (last) return;
    std::stable_sort(children.begin(), children.end(),
                     [](const Child& a, const Child& b) { return a.bound > b.bound; });
    for (const Child& child : children) {
      if (child.bound <= Threshold()) break;  // sorted: the rest cannot do better
      const double saved_frames = child.tower >= 0 ? frames_[child.tower] : 0.0;
      Assign(r, child.tower);
      Branch(depth + 1);
      restore(child.tower, saved_frames);
    }
  }

  // Upper bound of the objective over every completion of candidates order_[0..depth).
  double Bound(int depth) {
    const int left = p_.candidates() - depth;
    const int k = std::min(free_total_, left);
    const double soc_base = p_.fixed_soc + soc_ + idle_suffix_[depth];
    const double joint = p_.data_weight * p_.data_scale() * sum_ + p_.soc_weight * soc_base +
                         top_joint_[depth][k];
    const double data = p_.data_weight > 0.0 ? DataBound(top_buffer_[depth][k]) : 0.0;
    const double split =
        p_.data_weight * data + p_.soc_weight * (soc_base + top_gain_[depth][k]);
    return std::min(joint, split);
  }

  // Largest R_data over the water-filling relaxation with at most `extra` frames added.
  double DataBound(double extra) {
    free_frames_.clear();
    for (int i = 0; i < p_.towers(); ++i) {
      if (free_[i] > 0) free_frames_.push_back(frames_[i]);
    }
    // No more frames can arrive: R_data is what it is, computed as the leaves compute it.
    if (free_frames_.empty() || !(extra > 0.0)) {
      return DataReward(p_.kind, frames_, p_.total_frames);
    }
    std::sort(free_frames_.begin(), free_frames_.end());
    const int m = static_cast<int>(free_frames_.size());
    double best = kMinusInfinity;
    double filled_sum = 0.0;
    double filled_sum_sq = 0.0;
    // Piece t: the t lowest free towers are raised to a common level in [lo, hi]; with the
    // others' sums a = S - filled and c = Q - filled squares, S = a + t level and
    // Q = c + t level^2.
    for (int t = 1; t <= m; ++t) {
      const double lo = free_frames_[t - 1];
      filled_sum += lo;
      filled_sum_sq += lo * lo;
      const double next = t < m ? free_frames_[t] : std::numeric_limits<double>::infinity();
      const double reach = (extra + filled_sum) / t;  // the level when all `extra` is poured
      const double hi = std::min(next, reach);
      const double a = sum_ - filled_sum;
      const double c = sum_sq_ - filled_sum_sq;
      best = std::max(best, PieceBound(t, a, c, lo, hi));
      if (reach <= next) break;
    }
    return best;
  }

  double PieceBound(int t, double a, double c, double lo, double hi) const {
    const double n = static_cast<double>(p_.towers());
    if (p_.kind == RewardKind::kNormalized) {
      // S^3 / (N Q T) along the piece; its stationary points solve t x^2 - 2 a x + 3 c = 0.
      const auto value = [&](double x) {
        const double s = a + t * x;
        const double q = c + t * x * x;
        return q > 0.0 ? s * s * s / (n * q * p_.total_frames) : 0.0;
      };
      double best = std::max(value(lo), value(hi));
      const double disc = a * a - 3.0 * t * c;
      if (disc >= 0.0) {
        for (double root : {(a - std::sqrt(disc)) / t, (a + std::sqrt(disc)) / t}) {
          if (root > lo && root < hi) best = std::max(best, value(root));
        }
      }
      return best;
    }
    // Paper form: S grows along the piece and sigma is at least its least value there; the
    // variance (c + t x^2) / N - (a + t x)^2 / N^2 is a convex quadratic, least at x = a / (N - t).
    const double x = t < p_.towers() ? std::clamp(a / (n - t), lo, hi) : lo;
    const double mean_sq = (c + t * x * x) / n;
    const double mean = (a + t * x) / n;
    const double variance = mean_sq - mean * mean - kVarianceSafety * mean_sq;
    return (a + t * hi) / (std::sqrt(std::max(variance, 0.0)) + kPaperSigma0Frames);
  }

  const MatchingProblem& p_;
  const int count_;
  const std::vector<int> order_;  // candidate decided at each depth
  std::vector<double> idle_suffix_;
  std::vector<std::vector<double>> top_gain_;    // [depth][k], soc units
  std::vector<std::vector<double>> top_buffer_;  // [depth][k], frames
  std::vector<std::vector<double>> top_joint_;   // [depth][k], objective units

  std::vector<double> frames_;  // d'_i with the decided candidates
  std::vector<int> free_;       // free panels per tower
  int free_total_ = 0;
  std::vector<int> tower_of_;  // per candidate; -1 for undecided or idle
  double sum_ = 0.0;           // S
  double sum_sq_ = 0.0;        // Q
  double soc_ = 0.0;           // soc total of the decided candidates
  std::vector<std::vector<Child>> children_;  // per depth, reused
  std::vector<double> free_frames_;           // DataBound's scratch
  std::priority_queue<Incumbent, std::vector<Incumbent>, WorseFirst> best_;
};

}  // namespace

Decision SolveExact(const State& state, double epsilon, RewardKind kind) {
  const MatchingProblem problem = BuildMatchingProblem(state, epsilon, kind);
  if (problem.candidates() == 0) return MakeDecision(state, problem, {});
  BranchAndBound search(problem, 1);
  search.Seed(LocalSearchMatching(problem));
  return MakeDecision(state, problem, search.Run().front().tower_of);
}

std::vector<Decision> SolveTopMatchings(const State& state, double epsilon, RewardKind kind,
                                        int count) {
  if (count < 1) {
    throw std::invalid_argument("SolveTopMatchings: count = " + std::to_string(count) +
                                ": must be >= 1");
  }
  const MatchingProblem problem = BuildMatchingProblem(state, epsilon, kind);
  if (problem.candidates() == 0) return {MakeDecision(state, problem, {})};
  BranchAndBound search(problem, count);
  std::vector<Decision> decisions;
  for (const Incumbent& found : search.Run()) {
    decisions.push_back(MakeDecision(state, problem, found.tower_of));
  }
  return decisions;
}

}  // namespace uavsim::scheduler
