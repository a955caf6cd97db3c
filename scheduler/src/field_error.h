// Error-message text shared by ValidateState, the JSON reader and the name lookups: "<field path> =
// <value>: <what is allowed>", numbers written back exactly, and the allowed names.
#pragma once

#include <string>
#include <vector>

namespace uavsim::scheduler {

/// Shortest text that reads back as the same double ("367697", "0.05", "-5", "inf").
std::string NumberText(double value);

/// "a, b, c": the allowed names of an error message.
std::string AllowedText(const std::vector<std::string>& names);

/// Throws StateError("<path> = <value>: <requirement>").
[[noreturn]] void ThrowFieldError(const std::string& path, const std::string& value,
                                  const std::string& requirement);

}  // namespace uavsim::scheduler
