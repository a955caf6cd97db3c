// The one check of the reward weight epsilon, shared by every entry point that takes one.
#pragma once

namespace uavsim::scheduler {

/// Throws std::invalid_argument unless epsilon is in [0, 1].
void CheckEpsilon(double epsilon);

}  // namespace uavsim::scheduler
