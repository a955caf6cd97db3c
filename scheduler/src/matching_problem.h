// One epoch's matching problem in flat arrays, built once from a State: what the solvers search.
//
// Only "candidates" can change the reward: alive UAVs with at least one feasible tower. Every
// other UAV is not scheduled whatever the matching, so its E'_j / E_j is a constant. The
// objective of a matching is
//
//   data_weight * R_data(d') + soc_weight * (fixed_soc + sum over candidates of their soc)
//
// with d'_i = d_i + the buffers of the candidates matched to i, a candidate's soc = E'_j / E_j of
// its option (idle_soc when not scheduled), data_weight = eps and soc_weight = (1 - eps) / M for
// the normalized reward (R_power a mean) or 1 - eps for the paper's (a sum). The normalized
// R_data's denominator sum d' + sum b' is the same for every matching (a scheduled buffer only
// moves to its tower), so it is the constant total_frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/reward.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

struct MatchingProblem {
  RewardKind kind = RewardKind::kNormalized;
  double epsilon = 0.0;
  double data_weight = 0.0;
  double soc_weight = 0.0;
  double fixed_soc = 0.0;     ///< sum of E'_j / E_j over the UAVs that are not candidates
  double total_frames = 0.0;  ///< sum_i d_i + sum over alive UAVs of b_j

  std::vector<double> tower_frames;  ///< d_i by tower index
  std::vector<int> panels;           ///< H_i by tower index, at most the number of candidates

  std::vector<int> uav_index;    ///< state index of each candidate, in state order
  std::vector<double> buffer;    ///< b_j of each candidate
  std::vector<double> idle_soc;  ///< E'_j / E_j of each candidate when not scheduled
  /// Candidate r's feasible towers (indices, increasing) are
  /// options[option_begin[r] .. option_begin[r + 1]).
  std::vector<int> options;
  std::vector<int> option_begin;
  /// pair_soc[r * towers() + i]: candidate r's E'_j / E_j at tower i, or kInfeasible.
  std::vector<double> pair_soc;

  static constexpr double kInfeasible = -1.0;

  int towers() const { return static_cast<int>(tower_frames.size()); }
  int candidates() const { return static_cast<int>(uav_index.size()); }

  /// The objective for tower frames d' and candidates' soc total `candidate_soc`.
  double Objective(const std::vector<double>& frames, double candidate_soc) const;
  /// R_data <= data_scale() * sum_i d'_i for every matching (J <= 1 over the constant total; sigma
  /// >= 0 for the paper form), which makes R_data's bound a sum over the delivered buffers.
  double data_scale() const {
    return kind == RewardKind::kNormalized ? (total_frames > 0.0 ? 1.0 / total_frames : 0.0) : 1.0;
  }
  /// Candidate r's largest soc gain over staying idle, at least 0.
  double best_gain(int r) const;
  /// An upper bound on what scheduling candidate r can add to the objective:
  /// data_weight * data_scale() * b_r + soc_weight * best_gain(r).
  double optimistic_value(int r) const {
    return data_weight * data_scale() * buffer[r] + soc_weight * best_gain(r);
  }
  /// Candidates by optimistic_value, largest first (ties by index): the greedy pass's order.
  std::vector<int> CandidatesByValue() const;

  /// R_data from the sums S = sum d'_i and Q = sum d'_i^2 alone (O(1), for incremental search;
  /// the paper form's sigma from Q / N - (S / N)^2 loses digits that Objective keeps).
  double DataFromSums(double sum, double sum_sq) const;
};

/// Validates `state` (StateError) and `epsilon` (std::invalid_argument) and builds the problem.
MatchingProblem BuildMatchingProblem(const State& state, double epsilon, RewardKind kind);

/// The decision for `matching` (ids): sorted by UAV id, reward terms from
/// Reward(Predict(...)) with `epsilon` and `kind`.
Decision DecisionFor(const State& state, std::vector<Assignment> matching, double epsilon,
                     RewardKind kind);

/// The decision for `tower_of_candidate` (a tower index per candidate, -1 for none): matching
/// sorted by UAV id, reward terms from Reward(Predict(...)).
Decision MakeDecision(const State& state, const MatchingProblem& problem,
                      const std::vector<int>& tower_of_candidate);

/// Records on `decision` who decided (Decision::solver), the work spent, and the proven upper
/// bound on the best reward with the relative gap; the bound is raised to the decision's reward
/// where rounding left it below (the bounds are computed from the solver's arrays, the reward
/// from Reward(Predict(...))). NaN: nothing proven.
void SetProof(Decision& decision, std::string solver, double upper_bound, std::int64_t nodes);

/// The objective of `tower_of_candidate`, from scratch.
double EvaluateMatching(const MatchingProblem& problem, const std::vector<int>& tower_of_candidate);

/// Greedy pass then local search (add, drop, move, replace, swap) to a local optimum: the
/// large-fleet heuristic, also the first incumbent of the exact search. A tower index per
/// candidate, -1 for none.
std::vector<int> LocalSearchMatching(const MatchingProblem& problem);

}  // namespace uavsim::scheduler
