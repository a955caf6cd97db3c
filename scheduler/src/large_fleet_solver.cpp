// Large-fleet heuristic: greedy pass, then local search with O(1) move evaluation.
//
// The search keeps the running sums S = sum d'_i, Q = sum d'_i^2 and the candidates' soc total,
// from which MatchingProblem::DataFromSums gives R_data, so the value of any move (it changes at
// most two towers and two candidates) is a handful of flops, whatever the fleet size.
#include <cmath>
#include <limits>
#include <vector>

#include "matching_problem.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

// A move is taken only when it gains more than this, relative to the objective: rounding of the
// running sums (about 1e-16 relative each step) must not make the search cycle.
constexpr double kRelativeGain = 1e-13;
// Passes over all candidates; each either improves or ends the search. Local optima are reached
// in far fewer passes (under 10 on the 1000 x 100 benchmark); this only bounds the worst case.
constexpr int kMaxPasses = 200;

class LocalSearch {
 public:
  explicit LocalSearch(const MatchingProblem& problem)
      : p_(problem),
        towers_(problem.towers()),
        tower_of_(problem.candidates(), -1),
        frames_(problem.tower_frames),
        occupants_(problem.towers()) {
    for (int r = 0; r < p_.candidates(); ++r) soc_ += p_.idle_soc[r];
    Resum();
  }

  // Candidates by optimistic value; each takes its best free tower if that improves.
  void Greedy() {
    for (int r : p_.CandidatesByValue()) {
      Move best;
      for (int k = p_.option_begin[r]; k < p_.option_begin[r + 1]; ++k) {
        const int i = p_.options[k];
        if (Full(i)) continue;
        Consider(best, Add(r, i), {Move::kAdd, r, i, -1});
      }
      if (best.gain > Threshold()) Apply(best);
    }
  }

  // One pass of best-improvement moves, candidate by candidate. Returns whether any was taken.
  bool ImprovePass() {
    bool improved = false;
    for (int r = 0; r < p_.candidates(); ++r) {
      Move best;
      const int at = tower_of_[r];
      if (at < 0) {
        for (int k = p_.option_begin[r]; k < p_.option_begin[r + 1]; ++k) {
          const int i = p_.options[k];
          if (!Full(i)) {
            Consider(best, Add(r, i), {Move::kAdd, r, i, -1});
          } else {
            for (int other : occupants_[i]) {
              Consider(best, Replace(r, other), {Move::kReplace, r, i, other});
            }
          }
        }
      } else {
        Consider(best, Drop(r), {Move::kDrop, r, -1, -1});
        for (int k = p_.option_begin[r]; k < p_.option_begin[r + 1]; ++k) {
          const int i = p_.options[k];
          if (i == at) continue;
          if (!Full(i)) Consider(best, Relocate(r, i), {Move::kRelocate, r, i, -1});
          for (int other : occupants_[i]) {
            if (Soc(other, at) == MatchingProblem::kInfeasible) continue;
            Consider(best, Swap(r, other), {Move::kSwap, r, i, other});
          }
        }
      }
      if (best.gain > Threshold()) {
        Apply(best);
        improved = true;
      }
    }
    Resum();  // drop the rounding the running sums gathered over the pass
    return improved;
  }

  const std::vector<int>& tower_of() const { return tower_of_; }

 private:
  struct Move {
    enum Kind { kNone, kAdd, kDrop, kRelocate, kReplace, kSwap };
    Kind kind = kNone;
    int uav = -1;    // the candidate that moves
    int tower = -1;  // where it goes (-1: nowhere)
    int other = -1;  // the candidate it replaces or swaps with
    double gain = 0.0;
  };

  double Soc(int r, int i) const {
    return i < 0 ? p_.idle_soc[r] : p_.pair_soc[static_cast<std::size_t>(r) * towers_ + i];
  }
  bool Full(int i) const { return static_cast<int>(occupants_[i].size()) >= p_.panels[i]; }
  double Value(double sum, double sum_sq, double soc) const {
    return p_.data_weight * p_.DataFromSums(sum, sum_sq) + p_.soc_weight * (p_.fixed_soc + soc);
  }
  double Threshold() const { return kRelativeGain * std::abs(value_); }

  // Gains of the moves. A tower's frames change by `delta`: Q changes by 2 d delta + delta^2.
  double SumSqChange(int i, double delta) const { return (2.0 * frames_[i] + delta) * delta; }
  double Add(int r, int i) const {
    const double b = p_.buffer[r];
    return Value(sum_ + b, sum_sq_ + SumSqChange(i, b), soc_ - Soc(r, -1) + Soc(r, i)) - value_;
  }
  double Drop(int r) const {
    const int i = tower_of_[r];
    const double b = p_.buffer[r];
    return Value(sum_ - b, sum_sq_ + SumSqChange(i, -b), soc_ - Soc(r, i) + Soc(r, -1)) - value_;
  }
  double Relocate(int r, int to) const {
    const int from = tower_of_[r];
    const double b = p_.buffer[r];
    return Value(sum_, sum_sq_ + SumSqChange(from, -b) + SumSqChange(to, b),
                 soc_ - Soc(r, from) + Soc(r, to)) -
           value_;
  }
  // Unscheduled r takes the panel of `other`, which becomes unscheduled.
  double Replace(int r, int other) const {
    const int i = tower_of_[other];
    const double delta = p_.buffer[r] - p_.buffer[other];
    return Value(sum_ + delta, sum_sq_ + SumSqChange(i, delta),
                 soc_ - Soc(r, -1) + Soc(r, i) - Soc(other, i) + Soc(other, -1)) -
           value_;
  }
  // Scheduled r and `other` exchange towers.
  double Swap(int r, int other) const {
    const int a = tower_of_[r];
    const int b = tower_of_[other];
    const double delta = p_.buffer[other] - p_.buffer[r];  // tower a gains it, tower b loses it
    return Value(sum_, sum_sq_ + SumSqChange(a, delta) + SumSqChange(b, -delta),
                 soc_ - Soc(r, a) - Soc(other, b) + Soc(r, b) + Soc(other, a)) -
           value_;
  }

  static void Consider(Move& best, double gain, Move move) {
    if (gain > best.gain) {
      move.gain = gain;
      best = move;
    }
  }

  void Assign(int r, int to) {
    const int from = tower_of_[r];
    const double b = p_.buffer[r];
    soc_ += Soc(r, to) - Soc(r, from);
    if (from >= 0) {
      sum_sq_ += SumSqChange(from, -b);
      frames_[from] -= b;
      sum_ -= b;
      std::erase(occupants_[from], r);
    }
    if (to >= 0) {
      sum_sq_ += SumSqChange(to, b);
      frames_[to] += b;
      sum_ += b;
      occupants_[to].push_back(r);
    }
    tower_of_[r] = to;
  }

  void Apply(const Move& move) {
    switch (move.kind) {
      case Move::kAdd:
      case Move::kDrop:
      case Move::kRelocate:
        Assign(move.uav, move.tower);
        break;
      case Move::kReplace:
        Assign(move.other, -1);
        Assign(move.uav, move.tower);
        break;
      case Move::kSwap: {
        const int from = tower_of_[move.uav];
        Assign(move.other, -1);
        Assign(move.uav, move.tower);
        Assign(move.other, from);
        break;
      }
      case Move::kNone:
        break;
    }
    value_ = Value(sum_, sum_sq_, soc_);
  }

  void Resum() {
    sum_ = 0.0;
    sum_sq_ = 0.0;
    for (double d : frames_) {
      sum_ += d;
      sum_sq_ += d * d;
    }
    value_ = Value(sum_, sum_sq_, soc_);
  }

  const MatchingProblem& p_;
  const int towers_;
  std::vector<int> tower_of_;                // tower index per candidate, -1 none
  std::vector<double> frames_;               // d'_i
  std::vector<std::vector<int>> occupants_;  // candidates matched to each tower
  double sum_ = 0.0;                         // S = sum d'_i
  double sum_sq_ = 0.0;                      // Q = sum d'_i^2
  double soc_ = 0.0;                         // candidates' soc total
  double value_ = 0.0;                       // objective of the current matching
};

}  // namespace

std::vector<int> LocalSearchMatching(const MatchingProblem& problem) {
  LocalSearch search(problem);
  search.Greedy();
  for (int pass = 0; pass < kMaxPasses && search.ImprovePass(); ++pass) {
  }
  return search.tower_of();
}

Decision SolveLargeFleet(const State& state, double epsilon, RewardKind kind) {
  const MatchingProblem problem = BuildMatchingProblem(state, epsilon, kind);
  Decision decision = MakeDecision(state, problem, LocalSearchMatching(problem));
  SetProof(decision, "heuristic", std::numeric_limits<double>::quiet_NaN(), 0);
  return decision;
}

}  // namespace uavsim::scheduler
