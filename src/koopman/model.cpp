#include "koopctl/koopman/model.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"

namespace koopctl::koopman {
namespace {

// An eigenvalue closer than this (relative to 1) to zero, or within this angle of the negative
// real axis, has no real principal logarithm that depends continuously on the data.
constexpr double kLogEigenvalueTolerance = 1e-8;

}  // namespace

void FitBlock::ReadFrom(ConfigNode& node, const std::string& key, FitBlock* value) {
  // Kept raw here: the model's constructor reads its declared part (it is built from fits too).
  if (node.Has(key)) value->json = node.Child(key).json();
  else node.Optional(key);
}

void BuildModelDictionaries(const DictionaryList& list, const DictionaryContext& context,
                            std::shared_ptr<const ConcatenatedDictionary>* lift,
                            std::shared_ptr<const ConcatenatedDictionary>* input_lift) {
  const std::vector<DictionarySpec>& items = list.specs;
  std::vector<std::shared_ptr<const Dictionary>> state_items, input_items;
  for (size_t i = 0; i < items.size(); ++i) {
    DictionaryContext item_context = context;
    item_context.where = context.where + "[" + std::to_string(i) + "]";
    item_context.seed = SubSeed(context.seed, i);  // same streams as BuildList
    std::shared_ptr<const Dictionary> item = MakeDictionary(items[i], item_context);
    (item->input_dim() > 0 ? input_items : state_items).push_back(std::move(item));
  }
  const int n = static_cast<int>(context.state_names.size());
  *lift = std::make_shared<ConcatenatedDictionary>(n, std::move(state_items));
  *input_lift = std::make_shared<ConcatenatedDictionary>(n, std::move(input_items));
  KOOPCTL_THROW_UNLESS((*lift)->size() > 0, context.where << ": expected at least one state dictionary (the lift), got "
                                                          << "only input_product items");
}

KoopmanModel::KoopmanModel(Method method, double dt, std::vector<std::string> state_names,
                           std::vector<std::string> input_names, const DictionaryList& dictionary, MatrixX A,
                           MatrixX B, MatrixX C, nlohmann::json fit, const std::string& source)
    : method_(method), dt_(dt), state_names_(std::move(state_names)), input_names_(std::move(input_names)),
      dictionary_(dictionary), A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), fit_(std::move(fit)) {
  DictionaryContext context;
  context.state_names = state_names_;
  context.input_names = input_names_;
  context.where = source + ": dictionary";
  BuildModelDictionaries(dictionary_, context, &lift_, &input_lift_);
  const Json fit_json = fit_;  // a named copy: ConfigNode keeps a reference, and fit_ is the other json type
  ConfigNode fit_node(fit_json, source, "fit");
  time_ = schema::Read<FitFields>(fit_node).time.options;
  delay_ = lift_->delay();
  const long p = lift_->size(), q = input_dim() + input_lift_->size(), n = state_dim();
  KOOPCTL_THROW_UNLESS(std::isfinite(dt_) && dt_ > 0, source << ": dt: expected a positive number, got " << dt_);
  KOOPCTL_THROW_UNLESS(A_.rows() == p && A_.cols() == p,
                       source << ": A: expected " << p << " x " << p << " (the lift size), got " << A_.rows() << " x "
                              << A_.cols());
  KOOPCTL_THROW_UNLESS(B_.rows() == p && B_.cols() == q,
                       source << ": B: expected " << p << " x " << q << ", got " << B_.rows() << " x " << B_.cols());
  KOOPCTL_THROW_UNLESS(C_.rows() == n && C_.cols() == p,
                       source << ": C: expected " << n << " x " << p << ", got " << C_.rows() << " x " << C_.cols());
  KOOPCTL_THROW_UNLESS(A_.allFinite() && B_.allFinite() && C_.allFinite(), source << ": A, B, C: expected finite entries");
  CA_ = C_ * A_;
  CB_ = C_ * B_;
  ComputeSpectrumAndGenerator();
}

void KoopmanModel::ComputeSpectrumAndGenerator() {
  Eigen::EigenSolver<MatrixX> solver(A_, /*computeEigenvectors=*/false);
  eigenvalues_.clear();
  if (solver.info() == Eigen::Success) {
    for (Eigen::Index i = 0; i < A_.rows(); ++i) eigenvalues_.push_back(solver.eigenvalues()[i]);
  }
  std::stable_sort(eigenvalues_.begin(), eigenvalues_.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  has_generator_ = false;
  F_.resize(0, 0), G_.resize(0, 0);
  if (solver.info() != Eigen::Success) {
    generator_reason_ = "the eigenvalues of A did not converge";
    return;
  }
  for (const auto& lambda : eigenvalues_) {
    std::ostringstream value;
    value.precision(17);
    value << lambda.real() << (lambda.imag() < 0 ? " - " : " + ") << std::abs(lambda.imag()) << "i";
    if (std::abs(lambda) < kLogEigenvalueTolerance) {
      generator_reason_ = "A has an eigenvalue at or near zero (" + value.str() + "): log(A) does not exist";
      return;
    }
    if (std::abs(std::arg(lambda)) > std::numbers::pi - kLogEigenvalueTolerance) {
      generator_reason_ = "A has an eigenvalue on or near the negative real axis (" + value.str() +
                          "): no real principal logarithm";
      return;
    }
  }
  // [[A, B], [0, I]] is the exact ZOH discretization of [[F, G], [0, 0]] (Van Loan), so its
  // principal logarithm divided by dt recovers the continuous-time generator.
  const long p = A_.rows(), q = B_.cols();
  MatrixX M = MatrixX::Identity(p + q, p + q);
  M.topLeftCorner(p, p) = A_;
  M.topRightCorner(p, q) = B_;
  const MatrixX L = M.log() / dt_;
  if (!L.allFinite()) {
    generator_reason_ = "the matrix logarithm of [[A, B], [0, I]] is not finite";
    return;
  }
  F_ = L.topLeftCorner(p, p);
  G_ = L.topRightCorner(p, q);
  has_generator_ = true;
  generator_reason_.clear();
}

VectorX KoopmanModel::Lift(const VectorX& x_aug) const {
  KOOPCTL_DEMAND(x_aug.size() == augmented_dim());
  VectorX z(lifted_dim());
  lift_->DoLift(x_aug.data(), nullptr, z.data());
  return z;
}

VectorX KoopmanModel::InputFeatures(const VectorX& x, const VectorX& u) const {
  KOOPCTL_DEMAND(x.size() >= state_dim() && u.size() == input_dim());
  VectorX phi(feature_dim());
  phi.head(input_dim()) = u;
  if (input_lift_->size() > 0) input_lift_->DoLift(x.data(), u.data(), phi.data() + input_dim());
  return phi;
}

VectorX KoopmanModel::StepLifted(const VectorX& z, const VectorX& u) const {
  KOOPCTL_DEMAND(z.size() == lifted_dim());
  const VectorX x = C_ * z;
  return A_ * z + B_ * InputFeatures(x, u);
}

VectorX KoopmanModel::PredictState(const VectorX& x_aug, const VectorX& u) const {
  return C_ * (A_ * Lift(x_aug) + B_ * InputFeatures(x_aug, u));
}

void KoopmanModel::AffineStep(const VectorX& x_aug, VectorX* f0, MatrixX* G) const {
  KOOPCTL_DEMAND(f0 != nullptr && G != nullptr);
  *f0 = CA_ * Lift(x_aug);  // n x p rather than p x p: with a selection C, the same bits as C (A z)
  G->resize(state_dim(), input_dim());
  // φ(x, u) is linear in u, so column i of G is C B φ(x, e_i).
  VectorX e = VectorX::Zero(input_dim());
  for (int i = 0; i < input_dim(); ++i) {
    e.setZero();
    e[i] = 1.0;
    G->col(i) = CB_ * InputFeatures(x_aug, e);
  }
}

VectorX KoopmanModel::AugmentState(const MatrixX& history) const {
  KOOPCTL_DEMAND(history.cols() == state_dim() && history.rows() >= delay_ + 1);
  VectorX x(augmented_dim());
  for (int lag = 0; lag <= delay_; ++lag) x.segment(lag * state_dim(), state_dim()) = history.row(history.rows() - 1 - lag).transpose();
  return x;
}

std::vector<std::string> KoopmanModel::lifted_names() const { return lift_->names(); }

nlohmann::json KoopmanModel::ToJson() const {
  ModelFile file;
  file.method = method_;
  file.dt = dt_;
  file.state_names = state_names_, file.input_names = input_names_;
  file.delay = delay_;
  file.dictionary.value = ConcatenationSpec{dictionary_};
  file.lifted_names = lift_->names();
  file.feature_names = input_names_;
  for (const auto& name : input_lift_->names()) file.feature_names.push_back(name);
  file.A.value = A_, file.B.value = B_, file.C.value = C_;
  for (const auto& lambda : eigenvalues_) file.eigenvalues.push_back({lambda.real(), lambda.imag()});
  file.fit.json = fit_;
  if (has_generator_) {
    file.generator = {{"F", schema::MatrixToJson(F_)}, {"G", schema::MatrixToJson(G_)}};
  } else {
    file.generator_reason = generator_reason_;
  }
  return nlohmann::json(schema::Write(file));
}

KoopmanModel KoopmanModel::FromJson(const Json& json, const std::string& source) {
  ConfigNode node(json, source, "");
  ModelFile file;
  schema::Read(node, &file);
  // A concatenation is the list it holds; any other spec is a list of one.
  const auto* concatenation = std::get_if<ConcatenationSpec>(&file.dictionary.value);
  const DictionaryList items = concatenation ? concatenation->items : DictionaryList{{file.dictionary}};
  MatrixX& A = file.A.value;
  MatrixX& B = file.B.value;
  MatrixX& C = file.C.value;
  // [] has no row to carry a column count: a 0-row C has p columns, a 0 x 0 B is p x 0.
  if (C.rows() == 0) C.resize(0, A.cols());
  if (B.rows() == 0 && B.cols() == 0) B.resize(A.rows(), 0);
  return KoopmanModel(file.method, file.dt, file.state_names, file.input_names, items, std::move(A), std::move(B),
                      std::move(C), std::move(file.fit.json), source);
}

MatrixX KoopmanModel::Rollout(const VectorX& x_aug, const MatrixX& u) const {
  KOOPCTL_DEMAND(x_aug.size() == augmented_dim() && u.cols() == input_dim());
  MatrixX x(u.rows(), state_dim());
  VectorX z = Lift(x_aug);
  for (long j = 0; j < u.rows(); ++j) {
    z = StepLifted(z, u.row(j).transpose());
    x.row(j) = (C_ * z).transpose();
  }
  return x;
}

}  // namespace koopctl::koopman
