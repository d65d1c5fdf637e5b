#pragma once
// Time-delay coordinates: {"type": "delay", "lags": d} lifts x̃ = [x_k, x_{k-1}, ..., x_{k-d}] to
// the past samples [x_{k-1}, ..., x_{k-d}] (n d functions; add `identity` for x_k itself).
//
// A model whose dictionary has delay d acts on the augmented state x̃ (see KoopmanModel::delay()
// and AugmentState()); its snapshots start at index d of each episode, so no lag reaches into
// another episode.

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

class DelayDictionary final : public Dictionary {
 public:
  DelayDictionary(std::vector<std::string> state_names, int lags);
  std::string type() const override { return "delay"; }
  int state_dim() const override { return static_cast<int>(state_names_.size()); }
  int delay() const override { return lags_; }
  int size() const override { return state_dim() * lags_; }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override { return {DelaySpec{lags_}}; }
  void DoLift(const double* x, const double* u, double* out) const override;

 private:
  std::vector<std::string> state_names_;
  int lags_;
};

}  // namespace koopctl::koopman
