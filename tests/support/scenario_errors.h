// Checks of the scenario loader's messages, shared by the scenario tests.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uavsim/engine/scenario.h"

namespace uavsim::testing {

/// Runs `load`, expecting an engine::ScenarioError; returns its message ("" and a failure if none).
inline std::string ErrorOf(const std::function<void()>& load) {
  try {
    load();
  } catch (const engine::ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError, but loading succeeded";
  return "";
}

/// Expects every one of `parts` in `message`.
inline void ExpectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "message does not mention \"" << part << "\":\n  " << message;
  }
}

}  // namespace uavsim::testing
