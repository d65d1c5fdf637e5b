#include "koopctl/tune/scenarios.hpp"

#include <cmath>
#include <set>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"

namespace koopctl::tune {
namespace {

bool IsNumberList(const Json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
  }
  return true;
}

// [lo, hi] of finite numbers, or [[lo...], [hi...]] of equal lengths, with lo <= hi.
void CheckRange(const Json& range, const std::string& where) {
  KOOPCTL_THROW_UNLESS(range.is_array() && range.size() == 2,
                       where << ": expected [lo, hi] or [[lo...], [hi...]], got " << range.dump());
  if (range[0].is_number()) {
    KOOPCTL_THROW_UNLESS(IsNumberList(range), where << ": expected finite numbers [lo, hi], got " << range.dump());
    KOOPCTL_THROW_UNLESS(range[0].get<double>() <= range[1].get<double>(),
                         where << ": inverted range, lo = " << range[0].dump() << " > hi = " << range[1].dump());
    return;
  }
  KOOPCTL_THROW_UNLESS(IsNumberList(range[0]) && IsNumberList(range[1]) && range[0].size() == range[1].size(),
                       where << ": expected [[lo...], [hi...]] of equal lengths, got " << range.dump());
  for (size_t i = 0; i < range[0].size(); ++i) {
    KOOPCTL_THROW_UNLESS(range[0][i].get<double>() <= range[1][i].get<double>(),
                         where << ": inverted range in entry " << i << ", lo = " << range[0][i].dump()
                               << " > hi = " << range[1][i].dump());
  }
}

// Scenario k draws each range in the order written from Rng(SubSeed(seed, k)).
void Draw(const ScenarioSample& sample, std::vector<Scenario>* out) {
  for (long k = 0; k < sample.count; ++k) {
    Rng rng(SubSeed(sample.seed, static_cast<std::uint64_t>(k)));
    Scenario s;
    s.name = "sample_" + std::to_string(k);
    s.sampled = true;
    for (const auto& item : sample.ranges.items()) {
      const Json& range = item.value();
      Json value;
      if (range[0].is_number()) {
        value = rng.Uniform(range[0].get<double>(), range[1].get<double>());
      } else {
        value = Json::array();
        for (size_t i = 0; i < range[0].size(); ++i) {
          value.push_back(rng.Uniform(range[0][i].get<double>(), range[1][i].get<double>()));
        }
      }
      s.set.push_back(item.key() + "=" + value.dump());  // dump() round-trips a double exactly
    }
    out->push_back(std::move(s));
  }
}

}  // namespace

void Scenario::Validate(const std::string& where) const {
  for (size_t i = 0; i < set.size(); ++i) {
    KOOPCTL_THROW_UNLESS(set[i].find('=') != std::string::npos,
                         where << ".set[" << i << "]: expected \"path=value\", got \"" << set[i] << "\"");
  }
}

void ScenarioSample::Validate(const std::string& where) const {
  KOOPCTL_THROW_UNLESS(ranges.is_object() && !ranges.empty(),
                       where << ".ranges: expected an object {\"path\": [lo, hi], ...}, got " << ranges.dump());
  for (const auto& item : ranges.items()) {
    std::string at = where;
    at.append(".ranges.").append(item.key());  // not where + "..." + key: GCC 12 -Wrestrict false positive
    CheckRange(item.value(), at);
  }
}

Json Scenario::ToJson() const {
  return {{"name", name}, {"weight", weight}, {"set", set}, {"sampled", sampled}};
}

ScenarioSet ReadScenarios(const Json* block, const std::string& source) {
  ScenarioSet result;
  if (block == nullptr || block->is_null()) {
    result.scenarios = {Scenario{}};
    return result;
  }
  std::vector<Scenario>& out = result.scenarios;
  if (block->is_array()) {
    KOOPCTL_THROW_UNLESS(!block->empty(), source << ": scenarios: expected a non-empty list of {\"name\", \"weight\", \"set\"}");
    for (size_t i = 0; i < block->size(); ++i) {
      ConfigNode item((*block)[i], source, "scenarios[" + std::to_string(i) + "]");
      out.push_back(schema::Read<Scenario>(item));
    }
  } else {
    KOOPCTL_THROW_UNLESS(block->is_object(), source << ": scenarios: expected a list of {\"name\", \"weight\", \"set\"} "
                                                       "or {\"list\": [...], \"sample\": {...}}, got "
                                                    << block->dump());
    ConfigNode node(*block, source, "scenarios");
    const auto read = schema::Read<ScenarioBlock>(node);
    out = read.list;
    if (read.sample) {
      result.sample = *read.sample;
      Draw(result.sample, &out);
    }
    KOOPCTL_THROW_UNLESS(!out.empty(), source << ": scenarios: neither a list nor a sample");
  }
  std::set<std::string> names;
  double total_weight = 0;
  for (const Scenario& s : out) {
    KOOPCTL_THROW_UNLESS(names.insert(s.name).second, source << ": scenarios: duplicate scenario \"" << s.name << "\"");
    total_weight += s.weight;
  }
  KOOPCTL_THROW_UNLESS(total_weight > 0, source << ": scenarios: every weight is zero; nothing to minimise");
  return result;
}

Json ScenariosSchema() {
  Json list = {{"type", "array"}, {"minItems", 1}, {"items", schema::ObjectSchema<Scenario>()}};
  return {{"oneOf", Json::array({list, schema::ObjectSchema<ScenarioBlock>()})}};
}

}  // namespace koopctl::tune
