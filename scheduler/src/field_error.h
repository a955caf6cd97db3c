// StateError messages: "<field path> = <value>: <what is allowed>", shared by ValidateState and the
// JSON reader so both name fields the same way.
#pragma once

#include <string>

namespace uavsim::scheduler {

/// Shortest text that reads back as the same double ("367697", "0.05", "-5", "inf").
std::string NumberText(double value);

/// Throws StateError("<path> = <value>: <requirement>").
[[noreturn]] void ThrowFieldError(const std::string& path, const std::string& value,
                                  const std::string& requirement);

}  // namespace uavsim::scheduler
