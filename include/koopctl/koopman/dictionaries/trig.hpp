#pragma once
// Trigonometric functions of chosen state components (angles), and of sums of them:
//
//   [sin(x_i), cos(x_i) for i in of] ++ [sin(x_a + x_b), cos(x_a + x_b) for (a, b) in sums]
//
// Spec: {"type": "trig", "of": [names or indices], "sums": [[a, b], ...]} (`sums` optional, entries
// names or indices; "sums": "pairs" takes every pair of `of`). A 2-link arm's M(q) and G(q) are
// built from cos(q2), sin(q1), sin(q1 + q2). The saved spec stores indices.

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

class TrigDictionary final : public Dictionary {
 public:
  TrigDictionary(std::vector<std::string> state_names, std::vector<int> of,
                 std::vector<std::pair<int, int>> sums);
  std::string type() const override { return "trig"; }
  int state_dim() const override { return static_cast<int>(state_names_.size()); }
  int size() const override { return 2 * static_cast<int>(of_.size() + sums_.size()); }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;

 private:
  std::vector<std::string> state_names_;
  std::vector<int> of_;
  std::vector<std::pair<int, int>> sums_;
};

}  // namespace koopctl::koopman
