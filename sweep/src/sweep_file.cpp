#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "uavsim/engine/python_policy.h"
#include "uavsim/engine/scenario_schema.h"
#include "uavsim/sweep/sweep.h"

namespace uavsim::sweep {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSweepKeys[] = {"name",   "scenario", "policies", "seeds", "duration_s",
                                      "render", "train",    "set",      "grid"};
constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMaxSeeds = 100000;

class Reader {
 public:
  explicit Reader(const fs::path& file) : file_(file) {}

  [[noreturn]] void Fail(const toml::node& node, const std::string& what) const {
    throw SweepError(file_.string() + ":" + std::to_string(node.source().begin.line) + ": " + what);
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw SweepError(file_.string() + ": " + what);
  }

  /// The value of `key` in [sweep] as TOML text (a --set value).
  static std::string Text(const toml::node& node) {
    std::ostringstream out;
    node.visit([&](const auto& v) { out << toml::toml_formatter(v, toml::format_flags::none); });
    return out.str();
  }

  const fs::path& file() const { return file_; }

 private:
  fs::path file_;
};

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

/// A [sweep.set] or [sweep.grid] key: dotted, and a scenario key.
void CheckScenarioKey(const Reader& r, const toml::node& node, const std::string& key,
                      const char* table) {
  if (engine::FindScenarioKey(key) == nullptr) {
    r.Fail(node, std::string("[sweep.") + table + "] key '" + key +
                     "' is not a scenario key; the keys are in docs/scenario-keys.md "
                     "(\"table.key\", quoted)");
  }
}

std::vector<std::int64_t> Seeds(const Reader& r, const toml::node& node) {
  std::vector<std::int64_t> seeds;
  if (const auto* n = node.as_integer()) {
    if (n->get() < 1 || n->get() > kMaxSeeds)
      r.Fail(node, "seeds = " + std::to_string(n->get()) + ": allowed: 1 to " +
                       std::to_string(kMaxSeeds) + " (seeds 1..n), or a list");
    for (std::int64_t s = 1; s <= n->get(); ++s) seeds.push_back(s);
    return seeds;
  }
  const toml::array* list = node.as_array();
  if (list == nullptr || list->empty())
    r.Fail(node, "seeds must be a count (1..n) or a non-empty list of seeds");
  std::set<std::int64_t> seen;
  for (const toml::node& s : *list) {
    const auto* n = s.as_integer();
    if (n == nullptr || n->get() < 0) r.Fail(s, "seeds: each seed is an integer, 0 to 2^63 - 1");
    if (!seen.insert(n->get()).second)
      r.Fail(s, "seeds: seed " + std::to_string(n->get()) + " twice");
    seeds.push_back(n->get());
  }
  return seeds;
}

std::vector<std::string> Policies(const Reader& r, const toml::node& node,
                                  const std::string& scenario) {
  const toml::array* list = node.as_array();
  if (list == nullptr || list->empty())
    r.Fail(node, "policies must be a non-empty list of policy names");
  std::vector<std::string> policies;
  for (const toml::node& p : *list) {
    const auto* name = p.as_string();
    if (name == nullptr) r.Fail(p, "policies: each is a policy's name (uavsim policies)");
    if (std::find(policies.begin(), policies.end(), name->get()) != policies.end()) {
      r.Fail(p, "policies: '" + name->get() + "' twice");
    }
    try {  // the scenario's own check of the name, with its list of what is allowed
      engine::LoadScenarioArgument(scenario, {{"scheduler.policy", name->get(), "policies"}});
    } catch (const engine::ScenarioError& e) {
      r.Fail(p, e.what());
    }
    policies.push_back(name->get());
  }
  return policies;
}

bool Boolean(const Reader& r, const toml::node& node, const char* key) {
  const auto* b = node.as_boolean();
  if (b == nullptr) r.Fail(node, std::string(key) + " must be true or false");
  return b->get();
}

/// [sweep.set] and [sweep.grid] into `spec`: scenario keys, each in one of them, the grid's a
/// non-empty list of values.
void ReadSetAndGrid(const Reader& r, const toml::table& sweep, SweepSpec& spec) {
  const fs::path& file = r.file();
  if (const toml::node* set = sweep.get("set")) {
    if (!set->is_table()) r.Fail(*set, "[sweep.set] must be a table of scenario keys");
    for (const auto& [key, value] : *set->as_table()) {
      const std::string k(key.str());
      CheckScenarioKey(r, value, k, "set");
      spec.set.push_back({k, Reader::Text(value),
                          file.string() + ":" + std::to_string(value.source().begin.line)});
    }
  }
  if (const toml::node* grid = sweep.get("grid")) {
    if (!grid->is_table())
      r.Fail(*grid, "[sweep.grid] must be a table of scenario keys, each a list of values");
    for (const auto& [key, value] : *grid->as_table()) {
      const std::string k(key.str());
      CheckScenarioKey(r, value, k, "grid");
      if (std::any_of(spec.set.begin(), spec.set.end(),
                      [&](const engine::ScenarioOverride& o) { return o.key == k; })) {
        r.Fail(value, "'" + k + "' is in [sweep.set] and [sweep.grid]; give it one place");
      }
      const toml::array* values = value.as_array();
      if (values == nullptr || values->empty())
        r.Fail(value, "[sweep.grid] '" + k + "' must be a non-empty list of values");
      GridAxis axis{k, {}};
      for (const toml::node& v : *values) axis.values.push_back(Reader::Text(v));
      spec.grid.push_back(std::move(axis));
    }
  }
}

}  // namespace

SweepSpec LoadSweepFile(const fs::path& file) {
  const Reader r(file);
  std::error_code error;
  if (!fs::is_regular_file(file, error)) r.Fail("no such file");
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw SweepError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  for (const auto& [key, node] : root) {
    if (key.str() != "sweep")
      r.Fail(node,
             "table [" + std::string(key.str()) + "] is not allowed; a sweep file holds [sweep]");
  }
  const toml::table* sweep = root["sweep"].as_table();
  if (sweep == nullptr) r.Fail("no [sweep] table");
  for (const auto& [key, node] : *sweep) {
    const std::string k(key.str());
    if (std::find(std::begin(kSweepKeys), std::end(kSweepKeys), k) == std::end(kSweepKeys)) {
      r.Fail(
          node,
          "key '" + k +
              "' is not allowed in [sweep]; allowed: name, scenario, policies, seeds, duration_s, "
              "render, train, [sweep.set], [sweep.grid]");
    }
  }
  SweepSpec spec;
  spec.file = file;
  const auto required = [&](const char* key) -> const toml::node& {
    const toml::node* node = sweep->get(key);
    if (node == nullptr) r.Fail(*sweep, std::string("[sweep] needs '") + key + "'");
    return *node;
  };
  const toml::node& name = required("name");
  if (!name.is_string() || name.as_string()->get().empty())
    r.Fail(name, "name must be a non-empty string");
  spec.name = name.as_string()->get();
  if (const toml::node* s = sweep->get("scenario")) {
    if (!s->is_string())
      r.Fail(*s, "scenario must be a built-in name (" + Joined(engine::BuiltinScenarioNames()) +
                     ") or a file");
    spec.scenario = s->as_string()->get();
    // A relative file is the sweep file's neighbour.
    const fs::path beside = file.parent_path() / spec.scenario;
    if (fs::path(spec.scenario).is_relative() && fs::is_regular_file(beside, error))
      spec.scenario = beside.string();
    try {
      engine::LoadScenarioArgument(spec.scenario);
    } catch (const engine::ScenarioError& e) {
      r.Fail(*s, e.what());
    }
  }
  spec.policies = Policies(r, required("policies"), spec.scenario);
  spec.seeds = Seeds(r, required("seeds"));
  if (const toml::node* d = sweep->get("duration_s")) {
    const std::optional<double> v = d->value<double>();
    if (!v || !(*v > 0.0) || !std::isfinite(*v))
      r.Fail(*d, "duration_s must be a number of seconds > 0");
    spec.duration_s = *v;
  }
  if (const toml::node* b = sweep->get("render")) spec.render = Boolean(r, *b, "render");
  if (const toml::node* b = sweep->get("train")) spec.train = Boolean(r, *b, "train");
  spec.render = spec.render || spec.train;
  ReadSetAndGrid(r, *sweep, spec);
  return spec;
}

std::vector<SweepPoint> Points(const SweepSpec& spec) {
  std::size_t combos = 1;
  for (const GridAxis& axis : spec.grid) combos *= axis.values.size();
  std::vector<SweepPoint> points;
  for (std::size_t g = 0; g < combos; ++g) {
    // Grid point g: the last key's value changes fastest.
    std::vector<std::string> values(spec.grid.size());
    for (std::size_t rest = g, a = spec.grid.size(); a-- > 0;) {
      values[a] = spec.grid[a].values[rest % spec.grid[a].values.size()];
      rest /= spec.grid[a].values.size();
    }
    for (const std::string& policy : spec.policies) {
      for (const std::int64_t seed : spec.seeds) {
        SweepPoint p;
        p.grid_index = spec.grid.empty() ? -1 : static_cast<int>(g);
        p.policy = policy;
        p.seed = seed;
        p.grid_values = values;
        p.id = (spec.grid.empty() ? "" : "g" + std::to_string(g) + "-") +
               engine::PolicyLabel(policy) + "-s" + std::to_string(seed);
        p.overrides = spec.set;
        for (std::size_t a = 0; a < spec.grid.size(); ++a) {
          p.overrides.push_back({spec.grid[a].key, values[a],
                                 "[sweep.grid] " + spec.grid[a].key + " = " + values[a]});
        }
        p.overrides.push_back({"scheduler.policy", policy, "policies: " + policy});
        p.overrides.push_back(
            {"scenario.seed", std::to_string(seed), "seeds: " + std::to_string(seed)});
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

std::string ResolvedSweepToml(const SweepSpec& spec) {
  toml::table sweep;
  sweep.insert("name", spec.name);
  sweep.insert("scenario", spec.scenario);
  toml::array policies, seeds;
  for (const std::string& p : spec.policies) policies.push_back(p);
  for (const std::int64_t s : spec.seeds) seeds.push_back(s);
  sweep.insert("policies", policies);
  sweep.insert("seeds", seeds);
  if (spec.duration_s) sweep.insert("duration_s", *spec.duration_s);
  sweep.insert("render", spec.render);
  sweep.insert("train", spec.train);
  std::ostringstream out;
  out << "# The resolved sweep (docs/sweeps.md): what ran, seeds listed.\n";
  out << toml::table{{"sweep", sweep}} << "\n";
  // [sweep.set] and [sweep.grid] as their TOML text, in the file's order.
  const auto quoted = [](const std::string& key) { return "\"" + key + "\""; };
  if (!spec.set.empty()) {
    out << "\n[sweep.set]\n";
    for (const engine::ScenarioOverride& o : spec.set)
      out << quoted(o.key) << " = " << o.value << "\n";
  }
  if (!spec.grid.empty()) {
    out << "\n[sweep.grid]\n";
    for (const GridAxis& axis : spec.grid) {
      std::string values;
      for (const std::string& v : axis.values) values += (values.empty() ? "" : ", ") + v;
      out << quoted(axis.key) << " = [" << values << "]\n";
    }
  }
  return out.str();
}

}  // namespace uavsim::sweep
