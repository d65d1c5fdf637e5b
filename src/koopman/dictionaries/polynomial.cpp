#include "koopctl/koopman/dictionaries/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "koopctl/core/error.hpp"
#include "builders.hpp"

namespace koopctl::koopman {
namespace {

constexpr double kMaxFunctions = 1e6;

void Enumerate(int n, int remaining, int var, std::vector<int>& alpha, std::vector<std::vector<int>>& out) {
  if (var == n) {
    if (remaining == 0) out.push_back(alpha);
    return;
  }
  for (int e = remaining; e >= 0; --e) {
    alpha[var] = e;
    Enumerate(n, remaining - e, var + 1, alpha, out);
  }
  alpha[var] = 0;
}

std::string MonomialName(const std::vector<int>& alpha, const std::vector<std::string>& names,
                         const std::string& prefix) {
  std::string s;
  for (size_t i = 0; i < alpha.size(); ++i) {
    if (alpha[i] == 0) continue;
    if (!s.empty()) s += "*";
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on `prefix + "(" + ...` here.
    if (prefix.empty()) {
      s += names[i];
    } else {
      s.append(prefix).append("(").append(names[i]).append(")");
    }
    if (alpha[i] > 1) s.append("^").append(std::to_string(alpha[i]));
  }
  return s;
}


}  // namespace

double CountMultiIndices(int n, int degree) {
  // C(n + d, d) - 1 in floating point so that a huge request is measured, not overflowed.
  double c = 1;
  for (int k = 1; k <= degree; ++k) c = c * (n + k) / k;
  return c - 1;
}

std::vector<std::vector<int>> EnumerateMultiIndices(int n, int degree) {
  std::vector<std::vector<int>> out;
  std::vector<int> alpha(n, 0);
  for (int total = 1; total <= degree; ++total) Enumerate(n, total, 0, alpha, out);
  return out;
}

MonomialDictionary::MonomialDictionary(std::vector<std::string> state_names, int degree)
    : state_names_(std::move(state_names)), degree_(degree) {
  const int n = state_dim();
  alphas_ = EnumerateMultiIndices(n, degree_);
  std::map<std::vector<int>, int> index;
  for (size_t j = 0; j < alphas_.size(); ++j) index[alphas_[j]] = static_cast<int>(j);
  for (const auto& alpha : alphas_) {
    int v = 0;
    while (alpha[v] == 0) ++v;
    std::vector<int> parent = alpha;
    --parent[v];
    int total = 0;
    for (int e : parent) total += e;
    parent_.push_back(total == 0 ? -1 : index.at(parent));
    variable_.push_back(v);
  }
}

std::vector<std::string> MonomialDictionary::names() const {
  std::vector<std::string> out;
  for (const auto& alpha : alphas_) out.push_back(MonomialName(alpha, state_names_, ""));
  return out;
}

int MonomialDictionary::StateIndex(int i) const {
  // Degree-1 monomials come first in graded order, x_0 first.
  return i < state_dim() ? i : -1;
}

void MonomialDictionary::DoLift(const double* x, const double*, double* out) const {
  // Graded order puts every parent before its child.
  for (size_t j = 0; j < parent_.size(); ++j)
    out[j] = (parent_[j] < 0 ? 1.0 : out[parent_[j]]) * x[variable_[j]];
}

bool MonomialDictionary::DoJacobian(const double* x, const double* u, double* jac) const {
  // The product rule along the same parent chain: ∂(m_parent x_v) = ∂m_parent x_v + m_parent e_v.
  const int n = state_dim();
  thread_local std::vector<double> value;
  value.resize(parent_.size());
  DoLift(x, u, value.data());
  for (size_t j = 0; j < parent_.size(); ++j) {
    double* row = jac + j * n;
    const int v = variable_[j];
    if (parent_[j] < 0) {
      std::fill(row, row + n, 0.0);
      row[v] = 1.0;
      continue;
    }
    const double* parent = jac + static_cast<size_t>(parent_[j]) * n;
    for (int a = 0; a < n; ++a) row[a] = parent[a] * x[v];
    row[v] += value[parent_[j]];
  }
  return true;
}

HermiteDictionary::HermiteDictionary(std::vector<std::string> state_names, int degree, VectorX mean, VectorX std)
    : state_names_(std::move(state_names)), degree_(degree), mean_(std::move(mean)), std_(std::move(std)) {
  KOOPCTL_DEMAND(mean_.size() == state_dim() && std_.size() == state_dim());
  alphas_ = EnumerateMultiIndices(state_dim(), degree_);
}

std::vector<std::string> HermiteDictionary::names() const {
  std::vector<std::string> out;
  for (const auto& alpha : alphas_) {
    std::string s;
    for (size_t i = 0; i < alpha.size(); ++i) {
      if (alpha[i] == 0) continue;
      if (!s.empty()) s += "*";
      s += "He" + std::to_string(alpha[i]) + "(" + state_names_[i] + ")";
    }
    out.push_back(s);
  }
  return out;
}

DictionarySpec HermiteDictionary::Spec() const {
  HermiteSpec spec;
  spec.degree = degree_;
  spec.mean = std::vector<double>(mean_.begin(), mean_.end());
  spec.stddev = std::vector<double>(std_.begin(), std_.end());
  return {spec};
}

void HermiteDictionary::DoLift(const double* x, const double*, double* out) const {
  const int n = state_dim(), d = degree_;
  // He_k(ξ_i) for k = 0..d, by the three-term recurrence He_{k+1} = ξ He_k - k He_{k-1}.
  thread_local std::vector<double> table;
  table.assign(static_cast<size_t>(n) * (d + 1), 0.0);
  for (int i = 0; i < n; ++i) {
    const double xi = (x[i] - mean_[i]) / std_[i];
    double* h = table.data() + static_cast<size_t>(i) * (d + 1);
    h[0] = 1.0;
    if (d >= 1) h[1] = xi;
    for (int k = 1; k < d; ++k) h[k + 1] = xi * h[k] - k * h[k - 1];
  }
  for (size_t j = 0; j < alphas_.size(); ++j) {
    double p = 1.0;
    for (int i = 0; i < n; ++i) p *= table[static_cast<size_t>(i) * (d + 1) + alphas_[j][i]];
    out[j] = p;
  }
}

bool HermiteDictionary::DoJacobian(const double* x, const double*, double* jac) const {
  // ∂/∂x_a Π_i He_{α_i}(ξ_i) = He'_{α_a}(ξ_a) / std_a Π_{i≠a} He_{α_i}(ξ_i), He'_k = k He_{k-1}.
  const int n = state_dim(), d = degree_;
  thread_local std::vector<double> table;
  table.assign(static_cast<size_t>(n) * (d + 1), 0.0);
  for (int i = 0; i < n; ++i) {
    const double xi = (x[i] - mean_[i]) / std_[i];
    double* h = table.data() + static_cast<size_t>(i) * (d + 1);
    h[0] = 1.0;
    if (d >= 1) h[1] = xi;
    for (int k = 1; k < d; ++k) h[k + 1] = xi * h[k] - k * h[k - 1];
  }
  auto he = [&](int i, int k) { return table[static_cast<size_t>(i) * (d + 1) + k]; };
  for (size_t j = 0; j < alphas_.size(); ++j) {
    const std::vector<int>& alpha = alphas_[j];
    for (int a = 0; a < n; ++a) {
      double p = alpha[a] == 0 ? 0.0 : alpha[a] * he(a, alpha[a] - 1) / std_[a];
      for (int i = 0; i < n && p != 0.0; ++i)
        if (i != a) p *= he(i, alpha[i]);
      jac[j * n + a] = p;
    }
  }
  return true;
}

namespace internal {
namespace {

// The range is the spec's; the count depends on the number of states.
int Degree(int degree, const DictionaryContext& context) {
  const double count = CountMultiIndices(static_cast<int>(context.state_names.size()), degree);
  KOOPCTL_THROW_UNLESS(count <= kMaxFunctions, Join(context.where, "degree")
                                                   << ": degree " << degree << " of " << context.state_names.size()
                                                   << " states gives " << count << " functions, more than "
                                                   << kMaxFunctions);
  return degree;
}

}  // namespace

std::unique_ptr<Dictionary> Build(const MonomialsSpec& spec, const DictionaryContext& context) {
  return std::make_unique<MonomialDictionary>(context.state_names, Degree(spec.degree, context));
}

std::unique_ptr<Dictionary> Build(const HermiteSpec& spec, const DictionaryContext& context) {
  const int degree = Degree(spec.degree, context);
  const long n = static_cast<long>(context.state_names.size());
  VectorX mean, std;
  if (spec.mean && spec.stddev) {  // both or neither: HermiteSpec::Validate
    mean = Eigen::Map<const VectorX>(spec.mean->data(), static_cast<Eigen::Index>(spec.mean->size()));
    std = Eigen::Map<const VectorX>(spec.stddev->data(), static_cast<Eigen::Index>(spec.stddev->size()));
  } else {
    // Two passes over the episodes where they are: a stacked copy would cost as much as the data.
    KOOPCTL_THROW_UNLESS(context.data != nullptr && !context.data->empty(),
                         context.where << ": mean/std missing and no data to fit it from");
    double rows = 0;
    mean = VectorX::Zero(n), std = VectorX::Zero(n);
    for (const auto& e : *context.data) mean += e.colwise().sum().transpose(), rows += static_cast<double>(e.rows());
    KOOPCTL_THROW_UNLESS(rows > 0, context.where << ": no samples to fit mean/std from");
    mean /= rows;
    for (const auto& e : *context.data) std += (e.rowwise() - mean.transpose()).colwise().squaredNorm().transpose();
    std = (std / rows).cwiseSqrt();
    // A constant state would divide by zero; its Hermite terms are then constants of ξ = x - mean.
    for (long i = 0; i < n; ++i)
      if (!(std[i] > 0)) std[i] = 1.0;
  }
  KOOPCTL_THROW_UNLESS(mean.size() == n, Join(context.where, "mean") << ": expected " << n << " numbers, got "
                                                                     << mean.size());
  KOOPCTL_THROW_UNLESS(std.size() == n, Join(context.where, "std") << ": expected " << n << " numbers, got "
                                                                   << std.size());
  return std::make_unique<HermiteDictionary>(context.state_names, degree, mean, std);
}

}  // namespace internal
}  // namespace koopctl::koopman
