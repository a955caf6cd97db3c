// The scenario schema: every key a scenario may set, declared once with its type, unit, allowed
// values, default (the paper's value) and a line of documentation.
//
// Everything else about keys comes from this list: the paper scenario that is the base of every
// scenario (PaperScenarioToml), the loader's ranges and its rejection of unknown keys
// (engine/src/scenario.cpp), and the reference `uavsim scenario --keys` prints and
// docs/scenario-keys.md holds. Adding a key is its declaration in engine/src/scenario_schema.cpp
// and its use in the loader; `scripts/scenario-keys --write` then rewrites the two files.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace uavsim::engine {

/// The shortest text that reads back as `x`, so a value just outside a range never prints as its
/// bound ("100.0000001", not "100").
std::string ShortestText(double x);

/// An interval of allowed numbers, printed the way a reader expects: "(0, 100]".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true;
  bool hi_closed = true;

  static Range Positive(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, false, true};
  }
  static Range NonNegative(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, true, true};
  }
  static Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range Fraction() { return {0.0, 1.0, false, true}; }  ///< (0, 1]: an efficiency, a share

  bool Contains(double x) const;
  std::string str() const;
};

/// What a key's value must be.
enum class KeyKind {
  kInteger,  ///< an integer in [int_lo, int_hi]
  kNumber,   ///< a number in `range`
  kBoolean,
  kString,   ///< one of `choices()`, or any string the loader checks itself (no choices)
  kNumbers,  ///< an array of `length` numbers, each in `range`
  kStrings,  ///< an array of strings, each one of `choices()` and each once
  kOther,    ///< a structure the loader reads itself (tables of points, of probabilities)
};

struct ScenarioKey {
  std::string_view name;  ///< dotted, "simulation.physics_hz"
  KeyKind kind = KeyKind::kNumber;
  std::string_view unit;          ///< SI unit of the value, "" for none
  std::string_view default_toml;  ///< the paper's value as TOML; "" for an optional key
  std::string_view doc;           ///< what the key sets, in a line
  Range range = {};               ///< kNumber, kNumbers: each number's range
  std::int64_t int_lo = 0;        ///< kInteger
  std::int64_t int_hi = 0;
  int length = 0;                                          ///< kNumbers
  std::function<std::vector<std::string>()> choices = {};  ///< kString: the names allowed
  /// kString with choices: the form of the values allowed besides them ("py:FILE.py"); a value
  /// that starts as it does, up to and including its first ':', is the loader's to check.
  std::string_view open_choice = {};
  std::string_view also = {};  ///< what else the loader checks, in words ("must divide physics_hz")
  std::string_view other_type = "array";  ///< kOther: what the value is, in a word or two

  /// What the key allows, in words: "[10, 100000]", "(0, 1]", "table, random, ...".
  std::string Allowed() const;
  /// The choices of a kString key, comma-separated, its open_choice last; "" when it has none.
  std::string ChoiceList() const;
  /// Whether `value` is of the open_choice's form.
  bool OpenChoice(std::string_view value) const;
};

struct ScenarioTable {
  std::string_view name;  ///< "simulation"
  std::string_view doc;   ///< what the table holds; may span lines
  std::vector<ScenarioKey> keys;
  /// A list of tables (`[[sensors]]`), each of these keys; the keys an entry leaves out take their
  /// defaults, and a scenario that lists entries replaces the base's list whole.
  bool list = false;
};

/// Every scenario table and key, in the order the paper scenario lists them.
const std::vector<ScenarioTable>& ScenarioSchema();

/// The key named `name` (dotted), or nullptr.
const ScenarioKey* FindScenarioKey(std::string_view name);

/// The paper scenario as TOML, written from the schema's defaults: the base every scenario file
/// and `--set` override is laid over (assets/scenarios/paper.toml is this text).
std::string PaperScenarioToml();

/// The schema as a Markdown reference (docs/scenario-keys.md is this text).
std::string ScenarioKeysMarkdown();

/// The schema as a plain-text table for a terminal, one key a line.
std::string ScenarioKeysText();

}  // namespace uavsim::engine
