// The one check of a decision's time budget, shared by MakePolicy and NodeLimit.
#pragma once

namespace uavsim::scheduler {

/// Throws std::invalid_argument unless time_budget_s is a finite number of seconds > 0.
void CheckTimeBudget(double time_budget_s);

}  // namespace uavsim::scheduler
