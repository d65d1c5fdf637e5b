#pragma once
// Polynomial dictionaries over the current state x_k (size n).
//
//  monomials {"type": "monomials", "degree": d}
//    all monomials x^α with 1 <= |α| <= d (no constant: add `constant` for it), graded order;
//    C(n + d, d) - 1 functions. The degree-1 monomials are x itself (StateIndex(i) is exact).
//  hermite   {"type": "hermite", "degree": d[, "mean": [...], "std": [...]]}
//    tensor products Π_i He_{α_i}(ξ_i), 1 <= |α| <= d, of probabilists' Hermite polynomials
//    (He_0 = 1, He_1 = ξ, He_{k+1} = ξ He_k - k He_{k-1}) of the standardized state
//    ξ_i = (x_i - mean_i) / std_i, as in ACD-EDMD. mean/std are fitted from the data when absent
//    and always written to the spec.
// Both refuse more than 1e6 functions (InputError naming `degree` and the count) before
// enumerating them.

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

/// Multi-indices α (size n) with 1 <= |α| <= degree, graded then lexicographic.
std::vector<std::vector<int>> EnumerateMultiIndices(int n, int degree);
/// Number of such multi-indices, C(n + d, d) - 1, as a double (no overflow).
double CountMultiIndices(int n, int degree);

class MonomialDictionary final : public Dictionary {
 public:
  MonomialDictionary(std::vector<std::string> state_names, int degree);
  std::string type() const override { return "monomials"; }
  int state_dim() const override { return static_cast<int>(state_names_.size()); }
  int size() const override { return static_cast<int>(parent_.size()); }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override { return {MonomialsSpec{degree_}}; }
  int StateIndex(int i) const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  std::vector<std::string> state_names_;
  int degree_;
  std::vector<std::vector<int>> alphas_;
  // Monomial j = monomial parent_[j] times x[variable_[j]] (parent -1 = the constant 1), so the
  // lift costs one multiplication per function.
  std::vector<int> parent_, variable_;
};

class HermiteDictionary final : public Dictionary {
 public:
  HermiteDictionary(std::vector<std::string> state_names, int degree, VectorX mean, VectorX std);
  std::string type() const override { return "hermite"; }
  int state_dim() const override { return static_cast<int>(state_names_.size()); }
  int size() const override { return static_cast<int>(alphas_.size()); }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  std::vector<std::string> state_names_;
  int degree_;
  VectorX mean_, std_;
  std::vector<std::vector<int>> alphas_;
};

}  // namespace koopctl::koopman
