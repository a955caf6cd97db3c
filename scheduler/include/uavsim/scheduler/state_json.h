// The state and decision JSON formats (`uavsim schedule --state FILE.json`, the states a run dumps
// every epoch). docs/scheduler.md section 1.1, "The JSON format", documents them with an example.
#pragma once

#include <string>

#include "uavsim/scheduler/matching.h"
#include "uavsim/scheduler/state.h"

namespace uavsim::scheduler {

/// Parses a state strictly: malformed JSON (with the parser's line and column), a duplicate key,
/// a missing or unknown field, a wrong type, a non-integer id or panel count, and every violation
/// of ValidateState throw StateError naming the field path, e.g.
/// "uavs[3].energy_j = -5: must be in [0, capacity_j = 367697]".
State StateFromJson(const std::string& text);

/// Writes the format of docs/scheduler.md section 1.1, fields in its order, plus
/// `later_waypoints_xyz` and `expected_frames_per_epoch` for UAVs where they are not empty.
/// Numbers round-trip exactly through StateFromJson. `indent` spaces a level; -1 writes it all on
/// one line (what a Python policy's process reads, a line a state). Ends in a newline.
std::string StateToJson(const State& state, int indent = 2);

/// `{"matching": [{"uav": 0, "tower": 0}], "reward": ..., "r_data": ..., "r_power": ...,
/// "solver": "exact", "upper_bound": ..., "gap": ..., "nodes": ...}`; upper_bound and gap are null
/// when nothing is proven (NaN).
std::string DecisionToJson(const Decision& decision);

/// The same with `"wall_s": wall_s` last: the wall time the decision took, as `uavsim schedule`
/// measures it around Policy::Decide.
std::string DecisionToJson(const Decision& decision, double wall_s);

}  // namespace uavsim::scheduler
