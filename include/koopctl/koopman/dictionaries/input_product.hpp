#pragma once
// Input-lifted (bilinear) features: {"type": "input_product", "dictionary": [specs...]} gives
//
//   ψ(x) ⊗ u = [ψ_1(x) u_1, ..., ψ_1(x) u_m, ψ_2(x) u_1, ...]     (size(ψ) * m functions)
//
// for a sub-dictionary ψ (the concatenation of the listed specs; state dictionaries without delay).
// In a model they are input features φ(x, u) = [u, ψ(x) ⊗ u], so z+ = A z + B φ can carry a
// state-dependent input gain such as M(q)⁻¹ τ. Without an input (m = 0) the spec is an error.

#include "koopctl/koopman/dictionaries/concatenation.hpp"

namespace koopctl::koopman {

class InputProductDictionary final : public Dictionary {
 public:
  InputProductDictionary(std::unique_ptr<ConcatenatedDictionary> inner, std::vector<std::string> input_names);
  std::string type() const override { return "input_product"; }
  int state_dim() const override { return inner_->state_dim(); }
  int input_dim() const override { return static_cast<int>(input_names_.size()); }
  int size() const override { return inner_->size() * input_dim(); }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  std::unique_ptr<ConcatenatedDictionary> inner_;
  std::vector<std::string> input_names_;
};

}  // namespace koopctl::koopman
