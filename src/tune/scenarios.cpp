#include "koopctl/tune/scenarios.hpp"

#include <cmath>
#include <set>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"

namespace koopctl::tune {
namespace {

Scenario ReadListed(const Json& item, const std::string& source, const std::string& where) {
  ConfigNode node(item, source, where);
  Scenario s;
  s.name = node.String("name", std::nullopt);
  s.weight = node.Number("weight", 1.0, Range::NonNegative());
  if (const Json* set = node.Optional("set")) {
    KOOPCTL_THROW_UNLESS(set->is_array(), node.Where("set") << ": expected a list of \"path=value\" strings");
    for (const auto& o : *set) {
      KOOPCTL_THROW_UNLESS(o.is_string() && o.get<std::string>().find('=') != std::string::npos,
                           node.Where("set") << ": expected \"path=value\", got " << o.dump());
      s.set.push_back(o.get<std::string>());
    }
  }
  node.Finish();
  return s;
}

bool IsNumberList(const Json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
  }
  return true;
}

// Checks one range and returns its (lo, hi) as arrays (a scalar range has one entry and
// `scalar` set).
void CheckRange(const Json& range, const std::string& where, bool& scalar) {
  KOOPCTL_THROW_UNLESS(range.is_array() && range.size() == 2,
                       where << ": expected [lo, hi] or [[lo...], [hi...]], got " << range.dump());
  scalar = range[0].is_number();
  if (scalar) {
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

ScenarioSample ReadSample(ConfigNode& node, std::vector<Scenario>& out) {
  ScenarioSample sample;
  sample.count = node.Integer("count", std::nullopt, Range::Closed(1, 100000));
  sample.seed = static_cast<std::uint64_t>(node.Integer("seed", std::nullopt, Range::NonNegative()));
  const Json& ranges = node.Raw("ranges");
  KOOPCTL_THROW_UNLESS(ranges.is_object() && !ranges.empty(),
                       node.Where("ranges") << ": expected an object {\"path\": [lo, hi], ...}");
  std::vector<bool> scalar(ranges.size());
  size_t r = 0;
  for (const auto& item : ranges.items()) {
    bool is_scalar = false;
    CheckRange(item.value(), node.Where("ranges") + "." + item.key(), is_scalar);
    scalar[r++] = is_scalar;
  }
  node.Finish();
  sample.ranges = ranges;
  for (long k = 0; k < sample.count; ++k) {
    Rng rng(SubSeed(sample.seed, static_cast<std::uint64_t>(k)));
    Scenario s;
    s.name = "sample_" + std::to_string(k);
    s.sampled = true;
    r = 0;
    for (const auto& item : ranges.items()) {
      const Json& range = item.value();
      Json value;
      if (scalar[r++]) {
        value = rng.Uniform(range[0].get<double>(), range[1].get<double>());
      } else {
        value = Json::array();
        for (size_t i = 0; i < range[0].size(); ++i) {
          value.push_back(rng.Uniform(range[0][i].get<double>(), range[1][i].get<double>()));
        }
      }
      s.set.push_back(item.key() + "=" + value.dump());  // dump() round-trips a double exactly
    }
    out.push_back(std::move(s));
  }
  return sample;
}

}  // namespace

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
      out.push_back(ReadListed((*block)[i], source, "scenarios[" + std::to_string(i) + "]"));
    }
  } else {
    KOOPCTL_THROW_UNLESS(block->is_object(), source << ": scenarios: expected a list of {\"name\", \"weight\", \"set\"} "
                                                       "or {\"list\": [...], \"sample\": {...}}, got "
                                                    << block->dump());
    ConfigNode node(*block, source, "scenarios");
    if (const Json* list = node.Optional("list")) {
      KOOPCTL_THROW_UNLESS(list->is_array(), node.Where("list") << ": expected a list of {\"name\", \"weight\", \"set\"}");
      for (size_t i = 0; i < list->size(); ++i) {
        out.push_back(ReadListed((*list)[i], source, "scenarios.list[" + std::to_string(i) + "]"));
      }
    }
    if (node.Optional("sample")) {
      ConfigNode sample = node.Child("sample");
      result.sample = ReadSample(sample, out);
    }
    node.Finish();
    KOOPCTL_THROW_UNLESS(!out.empty(), source << ": scenarios: neither a list nor a sample");
  }
  std::set<std::string> names;
  double total_weight = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    KOOPCTL_THROW_UNLESS(names.insert(out[i].name).second,
                         source << ": scenarios: duplicate scenario \"" << out[i].name << "\"");
    total_weight += out[i].weight;
  }
  KOOPCTL_THROW_UNLESS(total_weight > 0, source << ": scenarios: every weight is zero; nothing to minimise");
  return result;
}

}  // namespace koopctl::tune
