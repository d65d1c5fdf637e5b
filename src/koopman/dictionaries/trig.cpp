#include "koopctl/koopman/dictionaries/trig.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"
#include "builders.hpp"

namespace koopctl::koopman {

TrigDictionary::TrigDictionary(std::vector<std::string> state_names, std::vector<int> of,
                               std::vector<std::pair<int, int>> sums)
    : state_names_(std::move(state_names)), of_(std::move(of)), sums_(std::move(sums)) {}

std::vector<std::string> TrigDictionary::names() const {
  std::vector<std::string> out;
  for (int i : of_) {
    out.push_back("sin(" + state_names_[i] + ")");
    out.push_back("cos(" + state_names_[i] + ")");
  }
  for (const auto& [a, b] : sums_) {
    const std::string arg = state_names_[a] + "+" + state_names_[b];
    out.push_back("sin(" + arg + ")");
    out.push_back("cos(" + arg + ")");
  }
  return out;
}

DictionarySpec TrigDictionary::Spec() const {
  TrigSpec spec;
  spec.of = of_;
  spec.sums = Json::array();
  for (const auto& [a, b] : sums_) spec.sums.push_back({a, b});
  return {spec};
}

void TrigDictionary::DoLift(const double* x, const double*, double* out) const {
  for (int i : of_) {
    *out++ = std::sin(x[i]);
    *out++ = std::cos(x[i]);
  }
  for (const auto& [a, b] : sums_) {
    *out++ = std::sin(x[a] + x[b]);
    *out++ = std::cos(x[a] + x[b]);
  }
}

bool TrigDictionary::DoJacobian(const double* x, const double*, double* jac) const {
  const int n = state_dim();
  std::fill(jac, jac + static_cast<size_t>(size()) * n, 0.0);
  for (int i : of_) {
    jac[i] = std::cos(x[i]);
    jac[n + i] = -std::sin(x[i]);
    jac += 2 * n;
  }
  for (const auto& [a, b] : sums_) {
    // += : a pair [a, a] is sin(2 x_a).
    const double c = std::cos(x[a] + x[b]), s = std::sin(x[a] + x[b]);
    jac[a] += c, jac[b] += c;
    jac[n + a] -= s, jac[n + b] -= s;
    jac += 2 * n;
  }
  return true;
}

namespace internal {

std::unique_ptr<Dictionary> Build(const TrigSpec& spec, const DictionaryContext& context) {
  const std::string of_key = Join(context.where, "of");
  std::vector<int> of;
  if (!spec.of.is_null()) {
    KOOPCTL_THROW_UNLESS(spec.of.is_array(), of_key << ": expected a list of state names or indices, got "
                                                    << spec.of.dump());
    for (const auto& ref : spec.of) of.push_back(ResolveState(ref, context, of_key));
  } else {
    for (size_t i = 0; i < context.state_names.size(); ++i) of.push_back(static_cast<int>(i));
  }
  std::vector<std::pair<int, int>> sums;
  const std::string sums_key = Join(context.where, "sums");
  if (!spec.sums.is_null()) {
    const Json& s = spec.sums;
    if (s.is_string()) {
      KOOPCTL_THROW_UNLESS(s.get<std::string>() == "pairs",
                           sums_key << ": expected \"pairs\" or a list of [a, b], got " << s.dump());
      for (size_t a = 0; a < of.size(); ++a)
        for (size_t b = a + 1; b < of.size(); ++b) sums.emplace_back(of[a], of[b]);
    } else {
      KOOPCTL_THROW_UNLESS(s.is_array(), sums_key << ": expected \"pairs\" or a list of [a, b], got " << s.dump());
      for (const auto& pair : s) {
        KOOPCTL_THROW_UNLESS(pair.is_array() && pair.size() == 2,
                             sums_key << ": expected pairs [a, b], got " << pair.dump());
        sums.emplace_back(ResolveState(pair[0], context, sums_key), ResolveState(pair[1], context, sums_key));
      }
    }
  }
  KOOPCTL_THROW_UNLESS(!of.empty() || !sums.empty(), of_key << ": expected at least one state, got []");
  return std::make_unique<TrigDictionary>(context.state_names, of, sums);
}

}  // namespace internal
}  // namespace koopctl::koopman
