#include "koopctl/tune/scenarios.hpp"

#include <set>

#include "koopctl/core/error.hpp"

namespace koopctl::tune {

Json Scenario::ToJson() const { return {{"name", name}, {"weight", weight}, {"set", set}}; }

std::vector<Scenario> ReadScenarios(const Json* block, const std::string& source) {
  if (block == nullptr || block->is_null()) return {Scenario{}};
  KOOPCTL_THROW_UNLESS(block->is_array() && !block->empty(),
                       source << ": scenarios: expected a non-empty list of {\"name\", \"weight\", \"set\"}, got "
                              << block->dump());
  std::vector<Scenario> out;
  std::set<std::string> names;
  double total_weight = 0;
  for (size_t i = 0; i < block->size(); ++i) {
    ConfigNode node((*block)[i], source, "scenarios[" + std::to_string(i) + "]");
    Scenario s;
    s.name = node.String("name", std::nullopt);
    KOOPCTL_THROW_UNLESS(names.insert(s.name).second, node.Where("name") << ": duplicate scenario \"" << s.name << "\"");
    s.weight = node.Number("weight", 1.0, Range::NonNegative());
    if (const Json* set = node.Optional("set")) {
      KOOPCTL_THROW_UNLESS(set->is_array(), node.Where("set") << ": expected a list of \"path=value\" strings");
      for (const auto& item : *set) {
        KOOPCTL_THROW_UNLESS(item.is_string() && item.get<std::string>().find('=') != std::string::npos,
                             node.Where("set") << ": expected \"path=value\", got " << item.dump());
        s.set.push_back(item.get<std::string>());
      }
    }
    node.Finish();
    total_weight += s.weight;
    out.push_back(std::move(s));
  }
  KOOPCTL_THROW_UNLESS(total_weight > 0, source << ": scenarios: every weight is zero; nothing to minimise");
  return out;
}

}  // namespace koopctl::tune
