#include "koopctl/koopman/dictionary.hpp"

#include <algorithm>
#include <utility>

#include "koopctl/core/config.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"
#include "dictionaries/builders.hpp"

namespace koopctl::koopman {
namespace {

// The one list of every implementation: a new dictionary is registered here and is then covered
// by the contract test.
const std::vector<std::pair<std::string, internal::Builder>>& Registry() {
  static const std::vector<std::pair<std::string, internal::Builder>> registry = {
      {"identity", internal::BuildIdentity},   {"constant", internal::BuildConstant},
      {"monomials", internal::BuildMonomials}, {"hermite", internal::BuildHermite},
      {"rbf", internal::BuildRbf},             {"trig", internal::BuildTrig},
      {"delay", internal::BuildDelay},         {"input_product", internal::BuildInputProduct},
      {"concatenation", internal::BuildConcatenation},
  };
  return registry;
}

}  // namespace

void Dictionary::Lift(const VectorX& x, const VectorX& u, double* out) const {
  KOOPCTL_DEMAND(x.size() >= static_cast<Eigen::Index>(state_dim()) * (delay() + 1));
  KOOPCTL_DEMAND(u.size() == input_dim() || input_dim() == 0);
  DoLift(x.data(), u.data(), out);
}

VectorX Dictionary::Lift(const VectorX& x, const VectorX& u) const {
  VectorX out(size());
  Lift(x, u, out.data());
  return out;
}

std::vector<std::string> DictionaryTypes() {
  std::vector<std::string> types;
  for (const auto& entry : Registry()) types.push_back(entry.first);
  return types;
}

std::unique_ptr<Dictionary> MakeDictionary(const nlohmann::json& spec, const DictionaryContext& context) {
  const std::string& where = context.where;
  if (spec.is_array()) return internal::BuildList(spec, context);
  KOOPCTL_THROW_UNLESS(spec.is_object() && spec.contains("type") && spec.at("type").is_string(),
                       where << ": expected a spec {\"type\": ...}, got " << spec.dump().substr(0, 120));
  const std::string type = spec.at("type").get<std::string>();
  for (const auto& [name, builder] : Registry()) {
    if (name == type) return builder(spec, context);
  }
  std::string known;
  std::vector<std::string> names;
  for (const auto& [name, builder] : Registry()) {
    known += (known.empty() ? "" : ", ") + name;
    names.push_back(name);
  }
  const std::string best = NearestWord(type, names);
  KOOPCTL_THROW(internal::Join(where, "type") << ": unknown dictionary type '" << type << "' ("
                                              << (best.empty() ? "" : "did you mean '" + best + "'? ")
                                              << "known: " << known << ")");
}

namespace internal {

int ResolveState(const nlohmann::json& ref, const DictionaryContext& context, const std::string& where) {
  const int n = static_cast<int>(context.state_names.size());
  if (ref.is_number_integer()) {
    const int i = ref.get<int>();
    KOOPCTL_THROW_UNLESS(i >= 0 && i < n, where << ": expected a state index in [0, " << n << "), got " << i);
    return i;
  }
  KOOPCTL_THROW_UNLESS(ref.is_string(), where << ": expected a state name or index, got " << ref.dump());
  const auto it = std::find(context.state_names.begin(), context.state_names.end(), ref.get<std::string>());
  KOOPCTL_THROW_UNLESS(it != context.state_names.end(),
                       where << ": '" << ref.get<std::string>() << "' is not a state");
  return static_cast<int>(it - context.state_names.begin());
}

MatrixX StackedData(const DictionaryContext& context, const std::string& where, const std::string& what) {
  KOOPCTL_THROW_UNLESS(context.data != nullptr && !context.data->empty(),
                       where << ": " << what << " missing and no data to fit it from");
  Eigen::Index rows = 0;
  for (const auto& e : *context.data) rows += e.rows();
  KOOPCTL_THROW_UNLESS(rows > 0, where << ": no samples to fit " << what << " from");
  MatrixX all(rows, context.data->front().cols());
  Eigen::Index r = 0;
  for (const auto& e : *context.data) {
    all.middleRows(r, e.rows()) = e;
    r += e.rows();
  }
  return all;
}

}  // namespace internal
}  // namespace koopctl::koopman
