#include "lookahead_policy.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "matching_problem.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

class LookaheadPolicy : public Policy {
 public:
  explicit LookaheadPolicy(const LookaheadOptions& options) : options_(options) {
    if (options.horizon_epochs < 1 || options.matchings_per_stage < 1 ||
        !(options.discount >= 0.0 && options.discount <= 1.0)) {
      throw std::invalid_argument(
          "lookahead: horizon_epochs and matchings_per_stage must be >= 1, discount in [0, 1]");
    }
  }

  Decision Decide(const State& state) override {
    ValidateState(state);
    // Epochs after this one that every alive UAV has a waypoint for, at most H - 1.
    std::size_t later = static_cast<std::size_t>(options_.horizon_epochs - 1);
    for (const UavSnapshot& uav : state.uavs) {
      if (uav.alive) later = std::min(later, uav.later_waypoints_xyz.size());
    }
    const int horizon = 1 + static_cast<int>(later);
    return BestPlan(state, horizon).first;
  }

  std::string name() const override { return "lookahead"; }

 private:
  // The first decision of the best plan over `stages` epochs from `state`, and the plan's value.
  std::pair<Decision, double> BestPlan(const State& state, int stages) const {
    if (stages == 1) {
      Decision best = SolveExact(state, options_.epsilon, options_.reward);
      const double value = best.reward;
      return {std::move(best), value};
    }
    std::vector<Decision> actions =
        SolveTopMatchings(state, options_.epsilon, options_.reward, options_.matchings_per_stage);
    const bool has_empty = std::any_of(actions.begin(), actions.end(),
                                       [](const Decision& d) { return d.matching.empty(); });
    if (!has_empty) actions.push_back(DecisionFor(state, {}, options_.epsilon, options_.reward));
    // The actions come best one-step reward first; a later one must be strictly better to win.
    std::size_t best = 0;
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < actions.size(); ++a) {
      const State next = AdvanceEpoch(state, Predict(state, actions[a].matching));
      const double value =
          actions[a].reward + options_.discount * BestPlan(next, stages - 1).second;
      if (value > best_value) {
        best = a;
        best_value = value;
      }
    }
    return {std::move(actions[best]), best_value};
  }

  LookaheadOptions options_;
};

}  // namespace

std::unique_ptr<Policy> MakeLookaheadPolicy(const LookaheadOptions& options) {
  return std::make_unique<LookaheadPolicy>(options);
}

}  // namespace uavsim::scheduler
