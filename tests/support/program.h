// Tests that run the `uavsim` program as a user does, each in a fresh working folder of its own.
// The program's path comes from UAVSIM_BIN (set by tests/CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "support/files.h"

namespace uavsim::testing {

inline constexpr int kBadInput = 2;  // app/main.cpp: input the user can fix

struct Result {
  int status = -1;     // exit status, or -1 when the program did not exit normally
  std::string output;  // stdout and stderr together
};

inline std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

inline bool Mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ProgramTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin = std::getenv("UAVSIM_BIN");
    ASSERT_NE(bin, nullptr) << "UAVSIM_BIN must name the uavsim program";
    bin_ = bin;
    ASSERT_TRUE(std::filesystem::is_regular_file(bin_)) << bin_;
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Parameterized names hold '/': one flat directory name per test.
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("uavsim_cli_test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir_);
    ASSERT_TRUE(std::filesystem::create_directories(dir_)) << dir_;
  }
  void TearDown() override {
    std::error_code ignored;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ignored);
  }

  /// `uavsim args...` as a shell command line, quoted.
  std::string CommandLine(const std::vector<std::string>& args) const {
    std::string command = ShellQuote(bin_.string());
    for (const std::string& a : args) command += " " + ShellQuote(a);
    return command;
  }

  /// Runs the shell command line `command` in dir_, capturing stdout and stderr.
  Result Shell(const std::string& command) const {
    const std::filesystem::path log = dir_ / ".uavsim_output";
    const std::string line = "cd " + ShellQuote(dir_.string()) + " && { " + command + "; } > " +
                             ShellQuote(log.string()) + " 2>&1";
    const int raw = std::system(line.c_str());
    Result r;
    r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.output = ReadFile(log);
    std::filesystem::remove(log);
    return r;
  }

  /// Runs `uavsim args...` in dir_, capturing stdout and stderr.
  Result Uavsim(const std::vector<std::string>& args) const { return Shell(CommandLine(args)); }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }

  /// Names in `dir`, sorted.
  std::set<std::string> Entries(const std::filesystem::path& dir) const {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      names.insert(e.path().filename().string());
    return names;
  }

  std::filesystem::path bin_;
  std::filesystem::path dir_;
};

}  // namespace uavsim::testing
