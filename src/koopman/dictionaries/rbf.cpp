#include "koopctl/koopman/dictionaries/rbf.hpp"

#include <cmath>
#include <limits>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"
#include "builders.hpp"

namespace koopctl::koopman {
namespace {

constexpr long kKMeansMaxSamples = 20000;
/// SubSeed stream of the k-means subsample (k-means itself draws from the item's seed).
constexpr std::uint64_t kSubsampleStream = 1;

}  // namespace

RbfDictionary::RbfDictionary(std::vector<std::string> state_names, RbfKernel kernel, double width, MatrixX centers,
                             Json fitted_from)
    : state_names_(std::move(state_names)), kernel_(kernel), width_(width), centers_(std::move(centers)),
      centers_t_(centers_.transpose()), fitted_from_(std::move(fitted_from)) {
  KOOPCTL_DEMAND(centers_.cols() == state_dim() && width_ > 0);
}

std::vector<std::string> RbfDictionary::names() const {
  std::vector<std::string> out;
  for (Eigen::Index j = 0; j < centers_.rows(); ++j) out.push_back(std::string("rbf") + std::to_string(j));
  return out;
}

DictionarySpec RbfDictionary::Spec() const {
  RbfSpec spec;
  spec.kernel = kernel_;
  spec.width = width_;
  spec.centers.points = centers_;
  spec.fitted_from = fitted_from_;
  return {spec};
}

void RbfDictionary::DoLift(const double* x, const double*, double* out) const {
  const Eigen::Map<const VectorX> xv(x, state_dim());
  const double inv_w2 = 1.0 / (width_ * width_);
  for (Eigen::Index j = 0; j < centers_t_.cols(); ++j) {
    const double r2 = (xv - centers_t_.col(j)).squaredNorm() * inv_w2;
    switch (kernel_) {
      // r² log r = r² log(r²) / 2; the limit at r = 0 is 0.
      case RbfKernel::kThinPlate: out[j] = r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0; break;
      case RbfKernel::kGaussian: out[j] = std::exp(-r2); break;
      case RbfKernel::kMultiquadric: out[j] = std::sqrt(1.0 + r2); break;
    }
  }
}

bool RbfDictionary::DoJacobian(const double* x, const double*, double* jac) const {
  // f(r²) with ∂r²/∂x = 2 (x - c) / width².
  const int n = state_dim();
  const Eigen::Map<const VectorX> xv(x, n);
  const double inv_w2 = 1.0 / (width_ * width_);
  for (Eigen::Index j = 0; j < centers_t_.cols(); ++j) {
    const VectorX diff = xv - centers_t_.col(j);
    const double r2 = diff.squaredNorm() * inv_w2;
    double df = 0;  // df/dr²
    switch (kernel_) {
      case RbfKernel::kThinPlate: df = r2 > 0 ? 0.5 * (std::log(r2) + 1.0) : 0.0; break;
      case RbfKernel::kGaussian: df = -std::exp(-r2); break;
      case RbfKernel::kMultiquadric: df = 0.5 / std::sqrt(1.0 + r2); break;
    }
    Eigen::Map<VectorX>(jac + j * n, n) = (2.0 * df * inv_w2) * diff;
  }
  return true;
}

MatrixX KMeans(const MatrixX& samples, int k, std::uint64_t seed, int max_iterations) {
  KOOPCTL_DEMAND(k >= 1 && samples.rows() >= k);
  Rng rng(seed);
  const Eigen::Index n = samples.rows();
  MatrixX centers(k, samples.cols());
  // k-means++ start: each new center drawn with probability proportional to D(x)².
  centers.row(0) = samples.row(static_cast<Eigen::Index>(rng.Below(static_cast<std::uint64_t>(n))));
  VectorX d2 = (samples.rowwise() - centers.row(0)).rowwise().squaredNorm();
  for (int c = 1; c < k; ++c) {
    const double total = d2.sum();
    Eigen::Index pick = 0;
    if (total > 0) {
      double target = rng.Uniform(0, total), acc = 0;
      for (pick = 0; pick < n - 1; ++pick) {
        acc += d2[pick];
        if (acc >= target) break;
      }
    } else {
      pick = static_cast<Eigen::Index>(rng.Below(static_cast<std::uint64_t>(n)));
    }
    centers.row(c) = samples.row(pick);
    d2 = d2.cwiseMin((samples.rowwise() - centers.row(c)).rowwise().squaredNorm());
  }
  std::vector<int> label(n, -1);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      (centers.rowwise() - samples.row(i)).rowwise().squaredNorm().minCoeff(&best);
      if (best != label[i]) label[i] = best, changed = true;
    }
    if (!changed) break;
    MatrixX sum = MatrixX::Zero(k, samples.cols());
    VectorX count = VectorX::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) sum.row(label[i]) += samples.row(i), count[label[i]] += 1;
    // An emptied cluster keeps its old center (deterministic, no re-seeding).
    for (int c = 0; c < k; ++c)
      if (count[c] > 0) centers.row(c) = sum.row(c) / count[c];
  }
  return centers;
}

namespace internal {

std::unique_ptr<Dictionary> Build(const RbfSpec& spec, const DictionaryContext& context) {
  const std::string& where = context.where;
  const long n = static_cast<long>(context.state_names.size());
  if (spec.centers.kmeans > 0) {
    const int k = spec.centers.kmeans;
    const std::string ckey = Join(where, "centers");
    MatrixX all = StackedData(context, ckey, "k-means centers");
    KOOPCTL_THROW_UNLESS(all.rows() >= k, Join(ckey, "kmeans") << ": " << k << " centers from only " << all.rows() << " samples");
    if (all.rows() > kKMeansMaxSamples) {
      // A seeded subsample keeps k-means cheap on 1e5+ snapshots; centers need no more.
      Rng rng(SubSeed(context.seed, kSubsampleStream));
      MatrixX sub(kKMeansMaxSamples, all.cols());
      for (long i = 0; i < kKMeansMaxSamples; ++i)
        sub.row(i) = all.row(static_cast<Eigen::Index>(rng.Below(static_cast<std::uint64_t>(all.rows()))));
      all = std::move(sub);
    }
    MatrixX centers = KMeans(all, k, context.seed);
    const Json fitted = {{"kmeans", k}, {"seed", context.seed}};
    return std::make_unique<RbfDictionary>(context.state_names, spec.kernel, spec.width, std::move(centers), fitted);
  }
  const MatrixX& centers = spec.centers.points;
  KOOPCTL_THROW_UNLESS(centers.rows() >= 1 && centers.cols() == n,
                       Join(where, "centers") << ": expected a non-empty list of points with " << n
                                              << " coordinates, got " << centers.rows() << " x " << centers.cols());
  return std::make_unique<RbfDictionary>(context.state_names, spec.kernel, spec.width, centers, spec.fitted_from);
}

}  // namespace internal
}  // namespace koopctl::koopman
