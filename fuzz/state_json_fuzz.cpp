// The scheduler's state JSON (`uavsim schedule --state`): a malformed state is a StateError, what
// `uavsim` answers with exit status 2; anything else is a finding. A state that loads is decided
// by the paper's policy, as the command does.
#include <cstddef>
#include <cstdint>
#include <string>

#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/state_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const uavsim::scheduler::State state = uavsim::scheduler::StateFromJson(text);
    if (state.uavs.size() <= 12) {
      uavsim::scheduler::MakePolicy("proposed", uavsim::scheduler::kPolicyDefaultEpsilon,
                                    uavsim::scheduler::RewardKind::kPaper, 1)
          ->Decide(state);
    }
  } catch (const uavsim::scheduler::StateError&) {
  }
  return 0;
}
