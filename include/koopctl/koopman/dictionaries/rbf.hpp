#pragma once
// Radial basis functions of the current state x_k (size n), one per center c_j:
//
//   r = |x - c_j| / width,   thin_plate: r² log r (0 at r = 0),  gaussian: exp(-r²),
//   multiquadric: sqrt(1 + r²).
//
// Spec: {"type": "rbf", "kernel": "thin_plate"|"gaussian"|"multiquadric", "width": w (> 0, default 1),
//        "centers": [[...n...], ...] | {"kmeans": K}}.
// {"kmeans": K} runs seeded k-means (k-means++ start, Lloyd iterations) on at most 20,000 samples
// drawn with the seed from all episodes; the saved spec stores the centers themselves (and the
// K and seed they came from under "fitted_from", for the record).

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman {

class RbfDictionary final : public Dictionary {
 public:
  /// centers: K x n.
  RbfDictionary(std::vector<std::string> state_names, RbfKernel kernel, double width, MatrixX centers,
                Json fitted_from = nullptr);
  std::string type() const override { return "rbf"; }
  int state_dim() const override { return static_cast<int>(state_names_.size()); }
  int size() const override { return static_cast<int>(centers_.rows()); }
  std::vector<std::string> names() const override;
  DictionarySpec Spec() const override;
  void DoLift(const double* x, const double* u, double* out) const override;
  bool DoJacobian(const double* x, const double* u, double* jac) const override;
  const MatrixX& centers() const { return centers_; }

 private:
  std::vector<std::string> state_names_;
  RbfKernel kernel_;
  double width_;
  MatrixX centers_;
  MatrixX centers_t_;  // n x K copy: one contiguous column per center for the hot loop
  Json fitted_from_;
};

/// Seeded k-means: K x n centers of the rows of `samples`. Deterministic for a given seed.
MatrixX KMeans(const MatrixX& samples, int k, std::uint64_t seed, int max_iterations = 100);

}  // namespace koopctl::koopman
