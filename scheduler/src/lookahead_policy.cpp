#include "lookahead_policy.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "matching_problem.h"
#include "time_budget.h"
#include "uavsim/scheduler/prediction.h"
#include "uavsim/scheduler/solvers.h"

namespace uavsim::scheduler {
namespace {

// A decision's searches share one node limit: the limit the budget buys each of the planned
// searches, times their number. A search may use all the nodes left but half a planned share for
// each search still to come: the first (stage 0: the action set and the proven bound) may go
// deep, every later one still gets at least half a share, and what one does not need goes to the
// next ones. Deterministic, like the limit.
class NodePool {
 public:
  NodePool(std::int64_t per_search, std::int64_t searches)
      : nodes_(per_search * searches), searches_(searches), reserve_(per_search / 2) {}
  std::int64_t Share() const {
    return std::max<std::int64_t>(1, nodes_ - std::max<std::int64_t>(searches_ - 1, 0) * reserve_);
  }
  void Spent(std::int64_t nodes) {
    nodes_ = std::max<std::int64_t>(0, nodes_ - nodes);
    --searches_;
    total_ += nodes;
  }
  std::int64_t total() const { return total_; }

 private:
  std::int64_t nodes_;
  std::int64_t searches_;
  std::int64_t reserve_;
  std::int64_t total_ = 0;
};

// Searches of a plan over `stages` epochs with K = `count`: one per node of the plan tree,
// 1 + A + ... + A^(stages - 1) with A = K + 1 actions per stage (fewer when fewer exist).
std::int64_t PlannedSearches(int stages, int count) {
  std::int64_t searches = 0;
  std::int64_t level = 1;
  for (int h = 0; h < stages; ++h) {
    searches += level;
    level *= count + 1;
  }
  return searches;
}

class LookaheadPolicy : public Policy {
 public:
  explicit LookaheadPolicy(const LookaheadOptions& options) : options_(options) {
    if (options.horizon_epochs < 1 || options.matchings_per_stage < 1 ||
        !(options.discount >= 0.0 && options.discount <= 1.0)) {
      throw std::invalid_argument(
          "lookahead: horizon_epochs and matchings_per_stage must be >= 1, discount in [0, 1]");
    }
    CheckTimeBudget(options.time_budget_s);
  }

  Decision Decide(const State& state) override {
    ValidateState(state);
    // Epochs after this one that every alive UAV has a waypoint for, at most H - 1.
    std::size_t later = static_cast<std::size_t>(options_.horizon_epochs - 1);
    for (const UavSnapshot& uav : state.uavs) {
      if (uav.alive) later = std::min(later, uav.later_waypoints_xyz.size());
    }
    int horizon = 1 + static_cast<int>(later);
    // The largest K, then H, whose planned searches each get kMinNodesPerSearch nodes.
    int count = options_.matchings_per_stage;
    const auto share = [&] {
      return NodeLimit(state, options_.time_budget_s,
                       static_cast<int>(std::min<std::int64_t>(PlannedSearches(horizon, count),
                                                               std::numeric_limits<int>::max())));
    };
    while (horizon > 1 && share() < kMinNodesPerSearch) {
      if (count > 1) {
        --count;
      } else {
        --horizon;
        count = options_.matchings_per_stage;
      }
    }
    const std::int64_t searches = PlannedSearches(horizon, count);
    // Capped where the pool's sums could overflow: some 10^16 nodes, years of search.
    NodePool pool(std::min(share(), kUnlimitedNodes / (2 * searches)), searches);
    Plan plan = BestPlan(state, horizon, count, pool);
    SetProof(plan.first, "lookahead", plan.one_step_bound, pool.total());
    return std::move(plan.first);
  }

  std::string name() const override { return "lookahead"; }

 private:
  struct Plan {
    Decision first;               // the first decision of the best plan
    double value = 0.0;           // the plan's discounted value
    double one_step_bound = 0.0;  // the stage's search's bound on the best one-step reward
  };

  // The best plan over `stages` epochs from `state`, K = `count`.
  Plan BestPlan(const State& state, int stages, int count, NodePool& pool) const {
    if (stages == 1) {
      Decision best = SolveExact(state, options_.epsilon, options_.reward, pool.Share());
      pool.Spent(best.nodes);
      const double value = best.reward;
      const double bound = best.upper_bound;
      return {std::move(best), value, bound};
    }
    std::vector<Decision> actions =
        SolveTopMatchings(state, options_.epsilon, options_.reward, count, pool.Share());
    pool.Spent(actions.front().nodes);
    const double bound = actions.front().upper_bound;
    const bool has_empty = std::any_of(actions.begin(), actions.end(),
                                       [](const Decision& d) { return d.matching.empty(); });
    if (!has_empty) actions.push_back(DecisionFor(state, {}, options_.epsilon, options_.reward));
    // The actions come best one-step reward first; a later one must be strictly better to win.
    std::size_t best = 0;
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < actions.size(); ++a) {
      const State next = AdvanceEpoch(state, Predict(state, actions[a].matching));
      const double value =
          actions[a].reward + options_.discount * BestPlan(next, stages - 1, count, pool).value;
      if (value > best_value) {
        best = a;
        best_value = value;
      }
    }
    return {std::move(actions[best]), best_value, bound};
  }

  LookaheadOptions options_;
};

}  // namespace

std::unique_ptr<Policy> MakeLookaheadPolicy(const LookaheadOptions& options) {
  return std::make_unique<LookaheadPolicy>(options);
}

}  // namespace uavsim::scheduler
