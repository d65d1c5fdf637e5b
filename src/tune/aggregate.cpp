#include "koopctl/tune/aggregate.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

#include "koopctl/core/error.hpp"

namespace koopctl::tune {

Aggregate Aggregate::FromJson(const Json& value, const std::string& where) {
  Aggregate a;
  if (value.is_string() && value.get<std::string>() == "mean") return a;
  if (value.is_string() && value.get<std::string>() == "max") {
    a.kind = Kind::kMax;
    return a;
  }
  if (value.is_object() && value.size() == 1 && value.contains("cvar")) {
    const Json& alpha = value["cvar"];
    KOOPCTL_THROW_UNLESS(alpha.is_number() && alpha.get<double>() > 0 && alpha.get<double>() < 1,
                         where << ".cvar: expected alpha in (0, 1) (the share of best cases left out), got "
                               << alpha.dump());
    a.kind = Kind::kCvar;
    a.alpha = alpha.get<double>();
    return a;
  }
  KOOPCTL_THROW(where << ": expected \"mean\", \"max\" or {\"cvar\": alpha}, got " << value.dump());
}

void Aggregate::ReadFrom(ConfigNode& node, const std::string& key, Aggregate* value) {
  if (const Json* raw = node.Optional(key)) *value = FromJson(*raw, node.Where(key));
}

Json Aggregate::ToJson(const Aggregate& value) {
  switch (value.kind) {
    case Kind::kMean: return "mean";
    case Kind::kMax: return "max";
    case Kind::kCvar: return {{"cvar", value.alpha}};
  }
  return nullptr;
}

Json Aggregate::JsonSchema() {
  const Json cvar = {{"type", "object"},
                     {"properties", {{"cvar", schema::NumberSchema(Range::Open(0, 1))}}},
                     {"required", Json::array({"cvar"})},
                     {"additionalProperties", false}};
  return {{"oneOf", Json::array({Json{{"enum", Json::array({"mean", "max"})}}, cvar})}};
}

double Aggregate::Combine(std::span<const double> costs, std::span<const double> weights) const {
  KOOPCTL_DEMAND(costs.size() == weights.size() && !costs.empty());
  if (kind == Kind::kMean) {
    double sum = 0;
    for (size_t s = 0; s < costs.size(); ++s) sum += weights[s] * costs[s];
    return sum;
  }
  if (kind == Kind::kMax) {
    double worst = -std::numeric_limits<double>::infinity();
    for (size_t s = 0; s < costs.size(); ++s) {
      if (weights[s] > 0) worst = std::max(worst, costs[s]);
    }
    return worst;
  }
  // CVaR: descending by cost; ties keep scenario order (stable sort), so the sum is reproducible.
  std::vector<size_t> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return costs[a] > costs[b]; });
  double total = 0;
  for (double w : weights) total += w;
  KOOPCTL_DEMAND(total > 0);
  const double tail = 1 - alpha;
  double mass = 0, sum = 0;
  for (size_t s : order) {
    const double p = weights[s] / total;
    const double take = std::min(p, tail - mass);
    if (take <= 0) break;
    sum += take * costs[s];
    mass += take;
  }
  return sum / mass;
}

}  // namespace koopctl::tune
