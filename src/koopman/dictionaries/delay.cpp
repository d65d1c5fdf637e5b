#include "koopctl/koopman/dictionaries/delay.hpp"

#include <algorithm>

#include "koopctl/core/error.hpp"
#include "builders.hpp"

namespace koopctl::koopman {

DelayDictionary::DelayDictionary(std::vector<std::string> state_names, int lags)
    : state_names_(std::move(state_names)), lags_(lags) {
  KOOPCTL_DEMAND(lags_ >= 1);
}

std::vector<std::string> DelayDictionary::names() const {
  std::vector<std::string> out;
  for (int lag = 1; lag <= lags_; ++lag)
    for (const auto& name : state_names_) out.push_back(name + "[k-" + std::to_string(lag) + "]");
  return out;
}

void DelayDictionary::DoLift(const double* x, const double*, double* out) const {
  // x̃ = [x_k, x_{k-1}, ...]: the past samples follow the current one.
  std::copy(x + state_dim(), x + state_dim() * (lags_ + 1), out);
}

namespace internal {

std::unique_ptr<Dictionary> Build(const DelaySpec& spec, const DictionaryContext& context) {
  return std::make_unique<DelayDictionary>(context.state_names, spec.lags);
}

}  // namespace internal
}  // namespace koopctl::koopman
