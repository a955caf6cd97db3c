#include "matching_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "epsilon_check.h"
#include "uavsim/scheduler/prediction.h"

namespace uavsim::scheduler {

double MatchingProblem::Objective(const std::vector<double>& frames, double candidate_soc) const {
  return data_weight * DataReward(kind, frames, total_frames) +
         soc_weight * (fixed_soc + candidate_soc);
}

double MatchingProblem::DataFromSums(double sum, double sum_sq) const {
  const double n = static_cast<double>(towers());
  if (kind == RewardKind::kNormalized) {
    if (!(total_frames > 0.0) || !(sum_sq > 0.0)) return 0.0;
    return sum * sum * sum / (n * sum_sq * total_frames);  // J * S / T
  }
  const double mean = sum / n;
  return sum / (std::sqrt(std::max(sum_sq / n - mean * mean, 0.0)) + kPaperSigma0Frames);
}

double MatchingProblem::best_gain(int r) const {
  double gain = 0.0;
  for (int k = option_begin[r]; k < option_begin[r + 1]; ++k) {
    gain =
        std::max(gain, pair_soc[static_cast<std::size_t>(r) * towers() + options[k]] - idle_soc[r]);
  }
  return gain;
}

std::vector<int> MatchingProblem::CandidatesByValue() const {
  std::vector<int> order(candidates());
  std::vector<double> value(candidates());
  for (int r = 0; r < candidates(); ++r) {
    order[r] = r;
    value[r] = optimistic_value(r);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return value[a] > value[b]; });
  return order;
}

MatchingProblem BuildMatchingProblem(const State& state, double epsilon, RewardKind kind) {
  ValidateState(state);
  CheckEpsilon(epsilon);
  MatchingProblem p;
  p.kind = kind;
  p.epsilon = epsilon;
  p.data_weight = epsilon;
  p.soc_weight = kind == RewardKind::kNormalized
                     ? (1.0 - epsilon) / static_cast<double>(state.uavs.size())
                     : 1.0 - epsilon;
  const int towers = static_cast<int>(state.towers.size());
  for (const TowerSnapshot& t : state.towers) {
    p.tower_frames.push_back(t.data_frames);
    p.panels.push_back(t.panels);
    p.total_frames += t.data_frames;
  }
  std::vector<double> row(towers);
  for (int j = 0; j < static_cast<int>(state.uavs.size()); ++j) {
    const UavSnapshot& uav = state.uavs[j];
    const double idle_soc = UnscheduledEnergy(state, j) / uav.capacity_j;
    if (!uav.alive) continue;  // E' = 0 and b' = 0: contributes nothing
    p.total_frames += uav.buffer_frames;
    bool any = false;
    for (int i = 0; i < towers; ++i) {
      row[i] = Feasible(state, j, i) ? ScheduledEnergy(state, j, i) / uav.capacity_j
                                     : MatchingProblem::kInfeasible;
      any = any || row[i] != MatchingProblem::kInfeasible;
    }
    if (!any) {
      p.fixed_soc += idle_soc;
      continue;
    }
    p.option_begin.push_back(static_cast<int>(p.options.size()));
    for (int i = 0; i < towers; ++i) {
      if (row[i] != MatchingProblem::kInfeasible) p.options.push_back(i);
    }
    p.pair_soc.insert(p.pair_soc.end(), row.begin(), row.end());
    p.uav_index.push_back(j);
    p.buffer.push_back(uav.buffer_frames);
    p.idle_soc.push_back(idle_soc);
  }
  p.option_begin.push_back(static_cast<int>(p.options.size()));
  // More panels than candidates are never all used: the solvers' tables stay small.
  for (int& panels : p.panels) panels = std::min(panels, std::max(p.candidates(), 1));
  return p;
}

Decision DecisionFor(const State& state, std::vector<Assignment> matching, double epsilon,
                     RewardKind kind) {
  std::sort(matching.begin(), matching.end(),
            [](const Assignment& a, const Assignment& b) { return a.uav < b.uav; });
  const RewardTerms terms = Reward(state, Predict(state, matching), epsilon, kind);
  Decision decision;
  decision.matching = std::move(matching);
  decision.reward = terms.reward;
  decision.r_data = terms.r_data;
  decision.r_power = terms.r_power;
  return decision;
}

Decision MakeDecision(const State& state, const MatchingProblem& problem,
                      const std::vector<int>& tower_of_candidate) {
  std::vector<Assignment> matching;
  for (int r = 0; r < problem.candidates(); ++r) {
    if (tower_of_candidate[r] < 0) continue;
    matching.push_back(
        {state.uavs[problem.uav_index[r]].id, state.towers[tower_of_candidate[r]].id});
  }
  return DecisionFor(state, std::move(matching), problem.epsilon, problem.kind);
}

void SetProof(Decision& decision, std::string solver, double upper_bound, std::int64_t nodes) {
  decision.solver = std::move(solver);
  decision.nodes = nodes;
  if (std::isnan(upper_bound)) {
    decision.upper_bound = std::numeric_limits<double>::quiet_NaN();
    decision.gap = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  decision.upper_bound = std::max(upper_bound, decision.reward);
  decision.gap = (decision.upper_bound - decision.reward) /
                 std::max(std::abs(decision.upper_bound), std::numeric_limits<double>::min());
}

double EvaluateMatching(const MatchingProblem& problem,
                        const std::vector<int>& tower_of_candidate) {
  std::vector<double> frames = problem.tower_frames;
  double soc = 0.0;
  for (int r = 0; r < problem.candidates(); ++r) {
    const int i = tower_of_candidate[r];
    if (i < 0) {
      soc += problem.idle_soc[r];
    } else {
      frames[i] += problem.buffer[r];
      soc += problem.pair_soc[static_cast<std::size_t>(r) * problem.towers() + i];
    }
  }
  return problem.Objective(frames, soc);
}

}  // namespace uavsim::scheduler
