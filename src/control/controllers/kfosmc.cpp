#include "koopctl/control/controllers/kfosmc.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "koopctl/core/error.hpp"
#include "koopctl/core/joint_names.hpp"
#include "model_joints.hpp"

namespace koopctl::control {
namespace {

FractionalSurface::Params Broadcast(const FosmcParams& p) {
  // Joint i's gains act on both its angle (y_i) and its velocity (y_{i+N}).
  const auto twice = [](const JointVec& v) {
    StateVec out(2 * v.size());
    out << v, v;
    return out;
  };
  return {twice(p.alpha), twice(p.beta), twice(p.kr), p.mu, p.variant, p.derivative_form,
          p.integral_form, p.fractional};
}

std::vector<std::string> SurfaceNames(long n) {
  std::vector<std::string> names;
  for (long i = 1; i <= n; ++i) names.push_back("s" + std::to_string(i));
  return names;
}

}  // namespace

Kfosmc::Kfosmc(const FosmcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
               double period, double regularization, std::optional<JointVec> torque_limit,
               const std::string& where)
    : params_(params.SizedTo(static_cast<int>(model->state_dim() / 2), "the Koopman model's arm")),
      model_(std::move(model)),
      regularization_(regularization),
      torque_limit_(torque_limit),
      joints_(static_cast<int>(params_.alpha.size())),
      surface_(params_.Surface(), period) {
  if (torque_limit_) schema::ResolveJoints(&*torque_limit_, joints_, where + ".torque_limit", "the Koopman model's arm");
  const std::vector<std::string> states = JointStateNames(joints_), inputs = JointInputNames(joints_);
  for (const auto& name : states) {
    state_index_.push_back(internal::ModelIndexOf(model_->state_names(), name, where, "state", "KFOSMC", joints_));
  }
  KOOPCTL_THROW_UNLESS(model_->state_dim() == 2 * joints_, where << ": the Koopman model has "
                                                                 << model_->state_dim() << " states; expected "
                                                                 << 2 * joints_);
  for (const auto& name : inputs) {
    input_index_.push_back(internal::ModelIndexOf(model_->input_names(), name, where, "input", "KFOSMC", joints_));
  }
  KOOPCTL_THROW_UNLESS(model_->input_dim() == joints_, where << ": the Koopman model has "
                                                             << model_->input_dim() << " inputs; expected " << joints_);
  if (model_->delay() > 0) {
    const double ratio = model_->dt() / period;
    stride_ = std::lround(ratio);
    KOOPCTL_THROW_UNLESS(stride_ >= 1 && std::abs(ratio - stride_) < 1e-9 * ratio,
                         where << ": a delay model's sample time " << model_->dt()
                               << " s must be a whole number of control periods (" << period << " s)");
  }
}

JointVec Kfosmc::Compute(const ControlInput& in) {
  const JointVec e = in.q_ref - in.q;
  const JointVec de = in.dq_ref - in.dq;
  const JointVec v = in.ddq_ref + surface_.Update(e, de, de);  // desired q̈

  StateVec measured(2 * joints_);
  measured << in.q, in.dq;
  const int n = model_->state_dim();
  VectorX& x = x_;  // scratch reused across samples: no allocation per step
  x.resize(model_->augmented_dim());
  const auto place = [&](const StateVec& m, int lag) {
    for (int i = 0; i < 2 * joints_; ++i) x[lag * n + state_index_[static_cast<size_t>(i)]] = m[i];
  };
  place(measured, 0);
  if (model_->delay() > 0) {
    history_.push_back(measured);
    const size_t keep = static_cast<size_t>(model_->delay() * stride_ + 1);
    if (history_.size() > keep) history_.erase(history_.begin());
    for (int lag = 1; lag <= model_->delay(); ++lag) {
      // Before enough history exists, the oldest measurement stands in (the arm was there).
      const long back = std::min<long>(lag * stride_, static_cast<long>(history_.size()) - 1);
      place(history_[history_.size() - 1 - static_cast<size_t>(back)], lag);
    }
  }
  model_->AffineStep(x, &f0_, &G_);
  const double dt = model_->dt();
  JointVec f_hat(joints_);
  JointMat G_hat(joints_, joints_);
  for (int r = 0; r < joints_; ++r) {
    const int row = state_index_[static_cast<size_t>(joints_ + r)];
    f_hat[r] = (f0_[row] - in.dq[r]) / dt;
    for (int c = 0; c < joints_; ++c) G_hat(r, c) = G_(row, input_index_[static_cast<size_t>(c)]) / dt;
  }
  JointVec tau;
  if (joints_ == 2) {
    // The paper's arm: the closed-form 2x2 inverse, the arithmetic its reproduction was recorded with.
    const Mat2 g = G_hat;
    const Mat2 normal = g.transpose() * g;
    const double lambda = regularization_ * 0.5 * normal.trace();
    tau = (normal + lambda * Mat2::Identity()).inverse() * (g.transpose() * Vec2(v - f_hat));
  } else {
    JointMat normal = G_hat.transpose().lazyProduct(G_hat);
    const double lambda = regularization_ * 0.5 * normal.trace();
    normal.diagonal().array() += lambda;
    tau = normal.ldlt().solve(G_hat.transpose().lazyProduct(v - f_hat));
  }
  return torque_limit_ ? JointVec(tau.cwiseMax(-*torque_limit_).cwiseMin(*torque_limit_)) : tau;
}

std::vector<std::string> Kfosmc::SignalNames() const { return SurfaceNames(joints_); }

void Kfosmc::Reset() {
  surface_.Reset();
  history_.clear();
}

void Kfosmc::Signals(std::span<double> out) const {
  for (int i = 0; i < joints_; ++i) out[static_cast<size_t>(i)] = surface_.s()[i];
}

std::vector<std::string> Kfosmc::GainNames() const {
  std::vector<std::string> names = FosmcParams::GainNames();
  names.push_back("regularization");
  return names;
}

void Kfosmc::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  if (name == "regularization") {
    KOOPCTL_THROW_UNLESS(joint < 0, where << ".regularization: one value for every joint; no joint " << joint);
    KOOPCTL_THROW_UNLESS(std::isfinite(value) && value >= 0,
                         where << ".regularization: expected a finite value >= 0, got " << value);
    regularization_ = value;
    return;
  }
  FosmcParams p = params_;
  if (!p.SetGain(name, joint, value, where)) Controller::SetGain(name, joint, value, where);
  p.Validate(where);
  surface_.SetParams(p.Surface());
  params_ = p;
}

ModelSpaceKfosmc::ModelSpaceKfosmc(const FosmcParams& params, model::LinearPlant model, double period)
    : params_(params.SizedTo(model.num_joints(), "the model space")),
      model_(std::move(model)),
      surface_(Broadcast(params_), period) {}

void ModelSpaceKfosmc::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  FosmcParams p = params_;
  if (!p.SetGain(name, joint, value, where)) Controller::SetGain(name, joint, value, where);
  p.Validate(where);
  surface_.SetParams(Broadcast(p));
  params_ = p;
}

JointVec ModelSpaceKfosmc::Compute(const ControlInput& in) {
  const Eigen::Index n = in.q.size();
  StateVec y(2 * n), y_d(2 * n), dy_d(2 * n);
  y << in.q, in.dq;
  y_d << in.q_ref, in.dq_ref;
  dy_d << in.dq_ref, in.ddq_ref;
  const StateVec e = y_d - y;
  // Under the law ẏ = K y + u = ẏ_d + w, so ė_k = -w; w is affine in the ė_k it is given (the
  // newest GL term of D^μ ė enters with weight 1), w(ė) = w(0) + J ė with J diagonal. Solving
  // ė = -w(ė) at each sample makes the sampled law consistent; feeding back the previous sample's
  // ė instead gives a loop gain α T^-μ ≫ 1 on this first-order model, which diverges at once.
  FractionalSurface at_zero(surface_), at_one(surface_);
  const StateVec w0 = at_zero.Update(e, StateVec::Zero(2 * n), e);
  const StateVec J = at_one.Update(e, StateVec::Ones(2 * n), e) - w0;
  const StateVec de = -w0.cwiseQuotient(StateVec::Ones(2 * n) + J);
  return dy_d - model_.K().lazyProduct(y) + surface_.Update(e, de, e);  // eqs. (40)–(42), corrected unless "paper"
}

void ModelSpaceKfosmc::Reset() { surface_.Reset(); }

std::string ModelSpaceKfosmc::Note() const {
  std::string note =
      "model space (paper eqs. 34-42): the law drives the linear model dy/dt = K y + u with the "
      "paper's K, not the arm; q, dq are the model's y and tau1..tauN the first N entries of u "
      "(an acceleration-level input), so these metrics say nothing about the robot";
  const std::string caveat = FractionalSurface::Caveat(surface_.params());
  return caveat.empty() ? note : note + "; " + caveat;
}

std::vector<std::string> ModelSpaceKfosmc::SignalNames() const { return SurfaceNames(model_.num_inputs()); }

void ModelSpaceKfosmc::Signals(std::span<double> out) const {
  for (int i = 0; i < model_.num_inputs(); ++i) out[static_cast<size_t>(i)] = surface_.s()[i];
}

}  // namespace koopctl::control
