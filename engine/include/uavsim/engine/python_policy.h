// Policies written in Python, on the command line: `--policy py:FILE.py`, FILE.py defining
// decide(state) -> matching (docs/python.md, "Python policies"). The file runs in a python3
// process of its own, which imports it once and answers a JSON line per epoch: the state in the
// format of docs/scheduler.md, the matching a list of {"uav": id, "tower": id}. The core links no
// Python; its matchings are checked like every policy's (scheduler::ExternalPolicy).
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "uavsim/scheduler/policy.h"

namespace uavsim::engine {

/// A policy file that cannot be a policy: bad input, which the program reports with exit status 2.
class PythonPolicyError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// What a policy name starts with when it names a Python file.
inline constexpr std::string_view kPythonPolicyPrefix = "py:";

/// Whether `name` is "py:FILE".
bool IsPythonPolicy(std::string_view name);

/// Why "py:FILE" cannot be a policy (FILE missing, not a regular file, not ending in .py), or ""
/// when it can.
std::string PythonPolicyFileProblem(std::string_view name);

/// A name fit for a folder and a plot's legend: "py:policies/learned.py" -> "py-learned"; any
/// other name is itself.
std::string PolicyLabel(const std::string& name);

/// The folder holding the `uavsim` Python package for this program: build/python beside a program
/// in its build tree, <prefix>/lib/python3/dist-packages for an installed one, else the build
/// tree this was built from. Throws std::runtime_error when none holds it.
std::filesystem::path PythonModuleDir();

/// The python3 that runs Python policies: $UAVSIM_PYTHON if set, else Debian's /usr/bin/python3
/// (which has numpy and torch), else python3 on the PATH.
std::string PythonProgram();

/// The policy "py:FILE": starts python3 with FILE imported and `uavsim` importable. Throws
/// PythonPolicyError when FILE cannot be a policy, fails to import or defines no callable decide,
/// and std::runtime_error when python3 cannot start.
std::unique_ptr<scheduler::Policy> MakePythonPolicy(const std::string& name, double epsilon,
                                                    scheduler::RewardKind reward);

/// scheduler::MakePolicy, or MakePythonPolicy for "py:FILE".
std::unique_ptr<scheduler::Policy> MakeAnyPolicy(
    const std::string& name, double epsilon, scheduler::RewardKind reward, std::uint64_t seed,
    double time_budget_s = scheduler::kPolicyDefaultTimeBudgetS);

}  // namespace uavsim::engine
