#pragma once
// Concatenation of dictionaries: ψ = [ψ_1; ψ_2; ...]. The config's `dictionary` list is one.
// Spec: {"type": "concatenation", "items": [specs...]} (a bare list of specs means the same).
// delay() and input_dim() are the largest of the items' (items with input_dim() > 0 must all share
// the same inputs). A model splits its concatenation into the state items (the lift) and the
// input-lifted items (see KoopmanModel).

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

class ConcatenatedDictionary final : public Dictionary {
 public:
  ConcatenatedDictionary(int state_dim, std::vector<std::shared_ptr<const Dictionary>> items);
  std::string type() const override { return "concatenation"; }
  int state_dim() const override { return state_dim_; }
  int delay() const override { return delay_; }
  int input_dim() const override { return input_dim_; }
  int size() const override { return size_; }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override;
  int StateIndex(int i) const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;
  const std::vector<std::shared_ptr<const Dictionary>>& items() const { return items_; }

 private:
  int state_dim_, delay_ = 0, input_dim_ = 0, size_ = 0;
  std::vector<std::shared_ptr<const Dictionary>> items_;
};

}  // namespace koopctl::koopman
