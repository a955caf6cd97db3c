// The reference solver: every feasible matching, each evaluated by the public model.
#include "epsilon_check.h"
#include "matching_problem.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {

Decision SolveBruteForce(const State& state, double epsilon, RewardKind kind) {
  ValidateState(state);
  CheckEpsilon(epsilon);
  Decision best;
  bool found = false;
  std::int64_t matchings = 0;
  ForEachFeasibleMatching(state, [&](const std::vector<Assignment>& matching) {
    ++matchings;
    const RewardTerms terms = Reward(state, Predict(state, matching), epsilon, kind);
    // Strictly better only: the first of equal matchings in enumeration order stays.
    if (found && !(terms.reward > best.reward)) return;
    found = true;
    best.matching = matching;
    best.reward = terms.reward;
    best.r_data = terms.r_data;
    best.r_power = terms.r_power;
  });
  SetProof(best, "exact", best.reward, matchings);
  return best;
}

}  // namespace uavsim::scheduler
