// The scenario schema against the loader: every declared key is read and checked as declared,
// the reference states the ranges the loader enforces, and a resolved scenario loads back to
// itself.
#include "uavsim/engine/scenario_schema.h"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/scenario_errors.h"
#include "uavsim/engine/scenario.h"

namespace uavsim::engine {
namespace {

using testing::ErrorOf;
using testing::ExpectMentions;

/// The table that declares `key`.
const ScenarioTable& TableOf(const ScenarioKey& key) {
  for (const ScenarioTable& table : ScenarioSchema()) {
    for (const ScenarioKey& k : table.keys) {
      if (&k == &key) return table;
    }
  }
  throw std::logic_error("undeclared key");
}

/// The message of loading the paper scenario with `key` = `value`: by --set, or for a key of a
/// list of tables (which --set cannot reach) by a file listing one entry with it.
std::string KeyError(const ScenarioKey& key, const std::string& value) {
  const ScenarioTable& table = TableOf(key);
  if (table.list) {
    const std::string leaf(key.name.substr(table.name.size() + 1));
    const std::string text = "[[" + std::string(table.name) + "]]\n" + leaf + " = " + value + "\n";
    return ErrorOf([&] { LoadScenarioText(text, "entry.toml"); });
  }
  return ErrorOf([&] { LoadPaperScenario({{std::string(key.name), value}}); });
}

std::vector<const ScenarioKey*> AllKeys() {
  std::vector<const ScenarioKey*> keys;
  for (const ScenarioTable& table : ScenarioSchema()) {
    for (const ScenarioKey& key : table.keys) keys.push_back(&key);
  }
  return keys;
}

/// A value of the wrong type for `key`: a string where anything else is wanted, else a number.
std::string WrongType(const ScenarioKey& key) {
  return key.kind == KeyKind::kString ? "12" : "'twelve'";
}

TEST(ScenarioSchema, NamesAreUniqueDottedAndInTheirTable) {
  std::set<std::string_view> names;
  for (const ScenarioTable& table : ScenarioSchema()) {
    for (const ScenarioKey& key : table.keys) {
      EXPECT_TRUE(names.insert(key.name).second) << key.name << " is declared twice";
      EXPECT_EQ(key.name.substr(0, table.name.size() + 1), std::string(table.name) + ".")
          << key.name;
      EXPECT_FALSE(key.doc.empty()) << key.name << " has no documentation";
    }
  }
  EXPECT_EQ(FindScenarioKey("fleet.altitude_m")->unit, "m");
  EXPECT_EQ(FindScenarioKey("fleet.altitude"), nullptr);
}

TEST(ScenarioSchema, EveryDeclaredKeyIsReadAndItsTypeChecked) {
  // A key the loader never read would be accepted and do nothing: each one, given a value of the
  // wrong type, must fail loading with a message that names it.
  for (const ScenarioKey* key : AllKeys()) {
    const std::string message = KeyError(*key, WrongType(*key));
    EXPECT_NE(message.find("'" + std::string(key->name) + "'"), std::string::npos)
        << key->name << ": " << message;
  }
}

TEST(ScenarioSchema, TheLoaderEnforcesTheRangesTheReferenceStates) {
  for (const ScenarioKey* key : AllKeys()) {
    const std::string name(key->name);
    std::vector<std::string> outside;
    if (key->kind == KeyKind::kInteger) {
      if (key->int_hi < std::numeric_limits<std::int64_t>::max())
        outside.push_back(std::to_string(key->int_hi + 1));
      outside.push_back(std::to_string(key->int_lo - 1));
    } else if (key->kind == KeyKind::kNumber || key->kind == KeyKind::kNumbers) {
      std::vector<double> values;
      if (std::isfinite(key->range.hi)) values.push_back(2.0 * key->range.hi + 1.0);
      if (std::isfinite(key->range.lo)) values.push_back(key->range.lo - 1.0);
      for (double v : values) {
        std::string text = ShortestText(v) + (std::floor(v) == v ? ".0" : "");
        if (key->kind == KeyKind::kNumbers) {
          std::string array = "[";
          for (int k = 0; k < key->length; ++k) array += (k ? ", " : "") + text;
          text = array + "]";
        }
        outside.push_back(text);
      }
    }
    for (const std::string& value : outside) {
      const std::string allowed =
          key->kind == KeyKind::kInteger
              ? "[" + std::to_string(key->int_lo) + ", " + std::to_string(key->int_hi) + "]"
              : key->range.str();
      ExpectMentions(KeyError(*key, value), {"'" + name + "'", "out of range", allowed});
      EXPECT_NE(key->Allowed().find(allowed), std::string::npos)
          << name << ": the reference says " << key->Allowed();
    }
  }
}

TEST(ScenarioSchema, ChoicesInTheReferenceAreTheOnesTheLoaderAccepts) {
  for (const ScenarioKey* key : AllKeys()) {
    if (!key->choices) continue;
    const std::string name(key->name);
    const std::string value = key->kind == KeyKind::kStrings ? "['no-such-name']" : "'no-such-name'";
    ExpectMentions(KeyError(*key, value), {"'" + name + "'", "not allowed", key->ChoiceList()});
  }
  // A choice the reference lists is one the loader takes.
  EXPECT_EQ(LoadPaperScenario({{"charging.departure", "when_full"}}).charging.departure,
            scheduler::Departure::kWhenFull);
}

TEST(ScenarioSchema, ThePaperScenarioHoldsEveryDefaultAndNothingElse) {
  const toml::table base = toml::parse(PaperScenarioToml());
  std::set<std::string> leaves;
  const auto add = [&](const std::string& table_name, const toml::table& table) {
    for (auto&& [key, node] : table) leaves.insert(table_name + "." + std::string(key.str()));
  };
  for (auto&& [table_name, node] : base) {
    if (const toml::array* list = node.as_array()) {  // a list of tables: its one entry
      ASSERT_EQ(list->size(), 1u) << table_name;
      add(std::string(table_name.str()), *list->front().as_table());
    } else {
      add(std::string(table_name.str()), *node.as_table());
    }
  }
  for (const ScenarioKey* key : AllKeys()) {
    const bool has_default = !key->default_toml.empty();
    EXPECT_EQ(leaves.erase(std::string(key->name)), has_default ? 1u : 0u) << key->name;
  }
  EXPECT_TRUE(leaves.empty()) << "undeclared in the base: " << *leaves.begin();
}

TEST(ScenarioSchema, AResolvedScenarioLoadsBackToItself) {
  // What `uavsim scenario` prints and a run folder keeps is a scenario of its own.
  for (const Scenario& s :
       {LoadBuiltinScenario("city"),
        LoadPaperScenario(
            {{"fleet.trajectory", "random"}, {"fleet.uavs", "30"}, {"towers.layout", "hex"}})}) {
    const Scenario again = LoadScenarioText(s.resolved_toml, "resolved.toml");
    EXPECT_EQ(again.resolved_toml, s.resolved_toml);
    EXPECT_EQ(again.uav_count(), s.uav_count());
    EXPECT_EQ(again.plan.waypoints_xy, s.plan.waypoints_xy);
  }
}

TEST(ScenarioSchema, TheReferenceListsEveryKey) {
  const std::string text = ScenarioKeysText();
  const std::string markdown = ScenarioKeysMarkdown();
  for (const ScenarioKey* key : AllKeys()) {
    const std::string leaf(key->name.substr(key->name.find('.') + 1));
    EXPECT_NE(text.find("\n" + std::string(key->name) + " "), std::string::npos) << key->name;
    EXPECT_NE(markdown.find("| `" + leaf + "` |"), std::string::npos) << key->name;
  }
}

}  // namespace
}  // namespace uavsim::engine
