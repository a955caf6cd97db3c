#include "uavsim/engine/python_policy.h"

#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "uavsim/engine/data_dir.h"
#include "uavsim/scheduler/state_json.h"

extern char** environ;

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

std::string FileOf(std::string_view name) {
  return std::string(name.substr(kPythonPolicyPrefix.size()));
}

/// The environment of the policy's process: this one's, with the `uavsim` package first on
/// PYTHONPATH.
std::vector<std::string> PolicyEnvironment() {
  std::string python_path = "PYTHONPATH=" + PythonModuleDir().string();
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    if (entry.rfind("PYTHONPATH=", 0) == 0) {
      if (entry.size() > 11) python_path += ":" + entry.substr(11);
    } else {
      env.push_back(entry);
    }
  }
  env.push_back(python_path);
  return env;
}

/// A policy file's python3 process, spoken to over a socket pair: a JSON line out, a JSON line
/// back (python/uavsim/policy_host.py).
class PolicyProcess {
 public:
  explicit PolicyProcess(const std::string& file) {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
      throw std::runtime_error(std::string("py:") + file + ": cannot make a socket (" +
                               std::strerror(errno) + ")");
    }
    socket_ = fds[0];
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    const std::string program = PythonProgram();
    std::vector<std::string> args = {program, "-m", "uavsim.policy_host", file};
    std::vector<std::string> env = PolicyEnvironment();
    std::vector<char*> argv, envp;
    for (std::string& a : args) argv.push_back(a.data());
    for (std::string& e : env) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    const int spawned =
        posix_spawnp(&pid_, program.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (spawned != 0) {
      close(socket_);
      throw std::runtime_error("py:" + file + ": cannot start " + program + " (" +
                               std::strerror(spawned) + ")");
    }
  }
  ~PolicyProcess() {
    close(socket_);  // the process reads the end of its input and exits
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  PolicyProcess(const PolicyProcess&) = delete;
  PolicyProcess& operator=(const PolicyProcess&) = delete;

  /// Sends `text`, a line ending in a newline.
  void Send(const std::string& text) {
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = send(socket_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error("the policy's python3 stopped answering (see its messages above)");
      sent += static_cast<std::size_t>(n);
    }
  }

  /// The next line the process answers, parsed; throws when it ends instead.
  nlohmann::json Receive() {
    std::size_t end;
    while ((end = buffer_.find('\n')) == std::string::npos) {
      char chunk[65536];
      const ssize_t n = recv(socket_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error(
            "the policy's python3 ended without answering (see its messages above)");
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
    const std::string line = buffer_.substr(0, end);
    buffer_.erase(0, end + 1);
    return nlohmann::json::parse(line);
  }

 private:
  int socket_ = -1;
  pid_t pid_ = 0;
  std::string buffer_;
};

class PythonFilePolicy : public scheduler::ExternalPolicy {
 public:
  PythonFilePolicy(const std::string& name, double epsilon, scheduler::RewardKind reward)
      : ExternalPolicy(name, epsilon, reward), process_(FileOf(name)) {
    const nlohmann::json hello = process_.Receive();
    if (hello.contains("error"))
      throw PythonPolicyError("policy " + name + ": " + hello.at("error").get<std::string>());
  }

 private:
  std::vector<scheduler::Assignment> Match(const scheduler::State& state, int epoch) override {
    process_.Send(scheduler::StateToJson(state, -1));
    const nlohmann::json reply = process_.Receive();
    const std::string at = "epoch " + std::to_string(epoch) + ": " + name();
    if (reply.contains("error"))
      throw std::runtime_error(at + ": " + reply.at("error").get<std::string>());
    const nlohmann::json& matching = reply.at("matching");
    std::vector<scheduler::Assignment> pairs;
    const auto refuse = [&](const std::string& why) {
      throw scheduler::MatchingError(at + " returned " + matching.dump() + "; " + why);
    };
    if (!matching.is_array()) refuse("expected a list of {\"uav\": id, \"tower\": id}");
    for (const nlohmann::json& pair : matching) {
      if (!pair.is_object() || !pair.contains("uav") || !pair.contains("tower")) {
        refuse("expected a list of {\"uav\": id, \"tower\": id}");
      }
      if (!pair["uav"].is_number_integer() || !pair["tower"].is_number_integer())
        refuse("ids must be integers");
      pairs.push_back({pair["uav"].get<int>(), pair["tower"].get<int>()});
    }
    return pairs;
  }

  PolicyProcess process_;
};

}  // namespace

bool IsPythonPolicy(std::string_view name) {
  return name.substr(0, kPythonPolicyPrefix.size()) == kPythonPolicyPrefix;
}

std::string PythonPolicyFileProblem(std::string_view name) {
  const fs::path file = FileOf(name);
  std::error_code error;
  if (file.extension() != ".py") return "'" + file.string() + "' is not a .py file";
  if (!fs::exists(file, error)) return file.string() + ": no such file";
  if (!fs::is_regular_file(file, error)) return file.string() + ": not a regular file";
  return "";
}

std::string PolicyLabel(const std::string& name) {
  return IsPythonPolicy(name) ? "py-" + fs::path(FileOf(name)).stem().string() : name;
}

fs::path PythonModuleDir() {
  std::vector<fs::path> candidates;
  if (const fs::path program = RunningProgram(); !program.empty()) {
    const fs::path bin = program.parent_path();
    candidates = {bin / "python", bin.parent_path() / "lib" / "python3" / "dist-packages"};
  }
  candidates.push_back(UAVSIM_BUILD_PYTHON_DIR);
  std::error_code error;
  for (const fs::path& dir : candidates) {
    if (fs::is_regular_file(dir / "uavsim" / "__init__.py", error)) return dir;
  }
  throw std::runtime_error(
      "no uavsim Python module beside " + RunningProgram().string() +
      " (build/python, or an installed lib/python3/dist-packages); build it with scripts/build");
}

std::string PythonProgram() {
  if (const char* env = std::getenv("UAVSIM_PYTHON"); env != nullptr && *env != '\0') return env;
  std::error_code error;
  return fs::exists("/usr/bin/python3", error) ? "/usr/bin/python3" : "python3";
}

std::unique_ptr<scheduler::Policy> MakePythonPolicy(const std::string& name, double epsilon,
                                                    scheduler::RewardKind reward) {
  if (const std::string problem = PythonPolicyFileProblem(name); !problem.empty()) {
    throw PythonPolicyError("policy " + name + ": " + problem);
  }
  return std::make_unique<PythonFilePolicy>(name, epsilon, reward);
}

std::unique_ptr<scheduler::Policy> MakeAnyPolicy(const std::string& name, double epsilon,
                                                 scheduler::RewardKind reward, std::uint64_t seed,
                                                 double time_budget_s) {
  if (!IsPythonPolicy(name))
    return scheduler::MakePolicy(name, epsilon, reward, seed, time_budget_s);
  return MakePythonPolicy(name, epsilon < 0.0 ? scheduler::kReportEpsilon : epsilon, reward);
}

}  // namespace uavsim::engine
