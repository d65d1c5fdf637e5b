#pragma once
// The two trivial dictionaries.
//  identity  {"type": "identity"}   ψ(x) = x_k (n functions; StateIndex(i) = i)
//  constant  {"type": "constant"}   ψ(x) = 1   (1 function; with it an affine drift is linear)

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

class IdentityDictionary final : public Dictionary {
 public:
  explicit IdentityDictionary(std::vector<std::string> state_names) : names_(std::move(state_names)) {}
  std::string type() const override { return "identity"; }
  int state_dim() const override { return static_cast<int>(names_.size()); }
  int size() const override { return state_dim(); }
  std::vector<std::string> names() const override { return names_; }
  DictionarySpec Spec() const override { return {IdentitySpec{}}; }
  int StateIndex(int i) const override { return i; }
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  std::vector<std::string> names_;
};

class ConstantDictionary final : public Dictionary {
 public:
  explicit ConstantDictionary(int state_dim) : state_dim_(state_dim) {}
  std::string type() const override { return "constant"; }
  int state_dim() const override { return state_dim_; }
  int size() const override { return 1; }
  std::vector<std::string> names() const override { return {"1"}; }
  DictionarySpec Spec() const override { return {ConstantSpec{}}; }
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  int state_dim_;
};

}  // namespace koopctl::koopman
