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

const char* KernelName(RbfKernel kernel) {
  switch (kernel) {
    case RbfKernel::kThinPlate: return "thin_plate";
    case RbfKernel::kGaussian: return "gaussian";
    case RbfKernel::kMultiquadric: return "multiquadric";
  }
  return "?";
}

}  // namespace

RbfDictionary::RbfDictionary(std::vector<std::string> state_names, RbfKernel kernel, double width, MatrixX centers,
                             nlohmann::json fitted_from)
    : state_names_(std::move(state_names)), kernel_(kernel), width_(width), centers_(std::move(centers)),
      centers_t_(centers_.transpose()), fitted_from_(std::move(fitted_from)) {
  KOOPCTL_DEMAND(centers_.cols() == state_dim() && width_ > 0);
}

std::vector<std::string> RbfDictionary::names() const {
  std::vector<std::string> out;
  for (Eigen::Index j = 0; j < centers_.rows(); ++j) out.push_back(std::string("rbf") + std::to_string(j));
  return out;
}

nlohmann::json RbfDictionary::ToJson() const {
  nlohmann::json spec = {{"type", "rbf"}, {"kernel", KernelName(kernel_)}, {"width", width_},
                         {"centers", internal::MatrixToJson(centers_)}};
  if (!fitted_from_.is_null()) spec["fitted_from"] = fitted_from_;
  return spec;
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

std::unique_ptr<Dictionary> BuildRbf(const nlohmann::json& spec, const DictionaryContext& context) {
  const std::string& where = context.where;
  CheckKeys(spec, {"type", "kernel", "width", "centers", "fitted_from"}, where);
  const std::string kernel_name = spec.contains("kernel") ? GetString(spec, "kernel", where) : "thin_plate";
  RbfKernel kernel;
  if (kernel_name == "thin_plate") kernel = RbfKernel::kThinPlate;
  else if (kernel_name == "gaussian") kernel = RbfKernel::kGaussian;
  else if (kernel_name == "multiquadric") kernel = RbfKernel::kMultiquadric;
  else KOOPCTL_THROW(Join(where, "kernel") << ": expected thin_plate, gaussian or multiquadric, got '" << kernel_name << "'");
  const double width = spec.contains("width") ? GetNumber(spec, "width", where) : 1.0;
  KOOPCTL_THROW_UNLESS(width > 0, Join(where, "width") << ": expected a positive number, got " << width);
  KOOPCTL_THROW_UNLESS(spec.contains("centers"), Join(where, "centers") << ": missing (a list of points or {\"kmeans\": K})");
  const auto& centers_spec = spec.at("centers");
  const long n = static_cast<long>(context.state_names.size());
  if (centers_spec.is_object()) {
    const std::string ckey = Join(where, "centers");
    CheckKeys(centers_spec, {"kmeans"}, ckey);
    const int k = GetInt(centers_spec, "kmeans", ckey);
    KOOPCTL_THROW_UNLESS(k >= 1 && k <= 100000, Join(ckey, "kmeans") << ": expected an integer in [1, 100000], got " << k);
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
    nlohmann::json fitted = {{"kmeans", k}, {"seed", context.seed}};
    return std::make_unique<RbfDictionary>(context.state_names, kernel, width, std::move(centers), fitted);
  }
  MatrixX centers = MatrixFromJson(centers_spec, Join(where, "centers"), n);
  KOOPCTL_THROW_UNLESS(centers.rows() >= 1 && centers.cols() == n,
                       Join(where, "centers") << ": expected a non-empty list of points with " << n
                                              << " coordinates, got " << centers.rows() << " x " << centers.cols());
  KOOPCTL_THROW_UNLESS(centers.allFinite(), Join(where, "centers") << ": expected finite coordinates");
  return std::make_unique<RbfDictionary>(context.state_names, kernel, width, std::move(centers),
                                         spec.value("fitted_from", nlohmann::json()));
}

}  // namespace internal
}  // namespace koopctl::koopman
