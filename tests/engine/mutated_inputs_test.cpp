// Mutated inputs as a hostile or careless user writes them (docs/testing.md, "Fuzzing"): 500
// scenario files and 500 scheduler states, each a seeded random byte, token or line mutation of a
// valid one from the fuzz corpus. Loaded in-process, every one either loads or is refused with the
// error the program answers with exit status 2: any other exception would be its exit status 1,
// and a crash or a sanitizer's report (scripts/test --sanitize) ends the test. A sample also goes
// through the program itself, whose exit status must be 0 or 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "support/files.h"
#include "uavsim/engine/scenario.h"
#include "uavsim/scheduler/policy.h"
#include "uavsim/scheduler/state_json.h"

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

constexpr int kCases = 500;

std::string Corpus(const std::string& name) {
  const std::string text = ReadFile(fs::path(UAVSIM_FUZZ_CORPUS_DIR) / name);
  EXPECT_FALSE(text.empty()) << name;
  return text;
}

/// One to four random edits: a byte flipped, a run of bytes deleted or inserted, a token replaced
/// by an edge of some range or type, a line duplicated or deleted.
std::string Mutate(std::string text, std::mt19937_64& rng) {
  static const std::vector<std::string> kEdges = {"0",
                                                  "-1",
                                                  "1",
                                                  "-0.0",
                                                  "1e308",
                                                  "-1e308",
                                                  "1e-320",
                                                  "nan",
                                                  "inf",
                                                  "-inf",
                                                  "9223372036854775808",
                                                  "2147483648",
                                                  "\"\"",
                                                  "\"x\"",
                                                  "true",
                                                  "[]",
                                                  "[[]]",
                                                  "{}",
                                                  "null",
                                                  "[1, 2",
                                                  "\"\\u0000\"",
                                                  "0x10",
                                                  "1_000",
                                                  "+5",
                                                  ".5"};
  static const std::regex kToken(
      R"(-?[0-9][0-9_.eE+-]*|"[^"\n]*"|true|false|null|[A-Za-z_][A-Za-z0-9_.]*)");
  const auto pick = [&rng](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const auto lines_of = [](const std::string& t) {
    std::vector<std::string> lines;
    std::size_t from = 0;
    for (std::size_t at = t.find('\n'); at != std::string::npos; at = t.find('\n', from)) {
      lines.push_back(t.substr(from, at - from));
      from = at + 1;
    }
    lines.push_back(t.substr(from));
    return lines;
  };
  const auto join = [](const std::vector<std::string>& lines) {
    std::string t;
    for (std::size_t i = 0; i < lines.size(); ++i) t += (i ? "\n" : "") + lines[i];
    return t;
  };
  for (std::size_t edits = 1 + pick(4); edits > 0; --edits) {
    switch (pick(6)) {
      case 0:
        if (!text.empty()) text[pick(text.size())] = static_cast<char>(pick(256));
        break;
      case 1:
        if (!text.empty()) text.erase(pick(text.size()), 1 + pick(16));
        break;
      case 2: {
        std::string bytes(1 + pick(8), '\0');
        for (char& c : bytes) c = static_cast<char>(pick(256));
        text.insert(pick(text.size() + 1), bytes);
        break;
      }
      case 3: {
        std::vector<std::pair<std::size_t, std::size_t>> tokens;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), kToken);
             it != std::sregex_iterator(); ++it) {
          tokens.emplace_back(it->position(), it->length());
        }
        if (!tokens.empty()) {
          const auto [at, length] = tokens[pick(tokens.size())];
          text.replace(at, length, kEdges[pick(kEdges.size())]);
        }
        break;
      }
      case 4: {
        std::vector<std::string> lines = lines_of(text);
        const std::string copy = lines[pick(lines.size())];
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size() + 1)), copy);
        text = join(lines);
        break;
      }
      default: {
        std::vector<std::string> lines = lines_of(text);
        if (lines.size() > 1)
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
        text = join(lines);
        break;
      }
    }
  }
  return text;
}

/// Counts of the inputs that loaded and that were refused.
struct Outcomes {
  int loaded = 0;
  int refused = 0;
};

/// kCases mutations of `originals`, in turn, each given to `load`, which must return or throw
/// `Refusal`: anything else is what the program's exit status 1 stands for.
template <typename Refusal, typename Load>
void ExpectLoadedOrRefused(const std::vector<std::string>& originals, std::uint64_t seed,
                           const Load& load) {
  std::mt19937_64 rng(seed);
  Outcomes o;
  for (int c = 0; c < kCases; ++c) {
    const std::string text = Mutate(originals[c % originals.size()], rng);
    try {
      load(text);
      ++o.loaded;
    } catch (const Refusal&) {
      ++o.refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << e.what() << "\n" << text;
    }
  }
  // Most mutations break the input; some leave it valid. Both happened, so the cases reached
  // past the parser.
  EXPECT_GT(o.refused, kCases / 4);
  EXPECT_GT(o.loaded, 0);
  EXPECT_EQ(o.loaded + o.refused, kCases);
}

TEST(MutatedInputs, ScenarioFilesLoadOrAreRefusedAsBadInput) {
  ExpectLoadedOrRefused<ScenarioError>(
      {Corpus("scenario/paper.toml"), Corpus("scenario/realistic.toml")}, 1,
      [](const std::string& text) { LoadScenarioText(text, "mutated.toml"); });
}

TEST(MutatedInputs, SchedulerStatesAreDecidedOrRefusedAsBadInput) {
  // As `uavsim schedule` does: load, then decide with the paper's policy.
  ExpectLoadedOrRefused<scheduler::StateError>(
      {Corpus("state_json/epoch_2.json"), Corpus("state_json/fleet-ids.json")}, 2,
      [](const std::string& text) {
        const scheduler::State state = scheduler::StateFromJson(text);
        scheduler::MakePolicy("proposed", scheduler::kPolicyDefaultEpsilon,
                              scheduler::RewardKind::kPaper, 1)
            ->Decide(state);
      });
}

TEST(MutatedInputs, TheProgramAnswersASampleWithStatusZeroOrTwo) {
  // A few of each through the program (each start costs some 0.6 s: the in-process cases above
  // are the bulk): the exception types above are the ones its exit status 2 stands for.
  const char* bin = std::getenv("UAVSIM_BIN");
  ASSERT_NE(bin, nullptr);
  const testing::ScratchDir dir("mutated_inputs");
  const std::string scenario = Corpus("scenario/paper.toml"),
                    state = Corpus("state_json/epoch_2.json");
  std::mt19937_64 rng(3);
  int refused = 0;
  for (int c = 0; c < 8; ++c) {
    const bool is_state = c % 2;
    const fs::path file = dir / ("case" + std::to_string(c) + (is_state ? ".json" : ".toml"));
    std::ofstream(file, std::ios::binary) << Mutate(is_state ? state : scenario, rng);
    const std::string command = std::string(bin) +
                                (is_state ? " schedule --state " : " scenario ") + file.string() +
                                " > " + (dir / "out").string() + " 2>&1";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << "case " << c << " ended by a signal";
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == 2) << "case " << c << ": status " << code << "\n"
                                        << ReadFile(dir / "out");
    refused += code == 2;
  }
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace uavsim::engine
