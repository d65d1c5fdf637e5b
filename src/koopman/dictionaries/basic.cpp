#include "koopctl/koopman/dictionaries/basic.hpp"

#include <algorithm>

#include "builders.hpp"

namespace koopctl::koopman {

void IdentityDictionary::DoLift(const double* x, const double*, double* out) const {
  std::copy(x, x + state_dim(), out);
}

void ConstantDictionary::DoLift(const double*, const double*, double* out) const { out[0] = 1.0; }

bool IdentityDictionary::DoJacobian(const double*, const double*, double* jac) const {
  const int n = state_dim();
  std::fill(jac, jac + n * n, 0.0);
  for (int i = 0; i < n; ++i) jac[i * n + i] = 1.0;
  return true;
}

bool ConstantDictionary::DoJacobian(const double*, const double*, double* jac) const {
  std::fill(jac, jac + state_dim(), 0.0);
  return true;
}

namespace internal {

std::unique_ptr<Dictionary> Build(const IdentitySpec&, const DictionaryContext& context) {
  return std::make_unique<IdentityDictionary>(context.state_names);
}

std::unique_ptr<Dictionary> Build(const ConstantSpec&, const DictionaryContext& context) {
  return std::make_unique<ConstantDictionary>(static_cast<int>(context.state_names.size()));
}

}  // namespace internal
}  // namespace koopctl::koopman
