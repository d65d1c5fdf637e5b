#include "koopctl/control/controllers/kfosmc.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::control {
namespace {

int IndexOf(const std::vector<std::string>& names, const std::string& name, const std::string& where,
            const char* what) {
  const auto it = std::find(names.begin(), names.end(), name);
  KOOPCTL_THROW_UNLESS(it != names.end(), where << ": the Koopman model has no " << what << " \"" << name
                                                << "\"; KFOSMC needs states q1,q2,dq1,dq2 and inputs tau1,tau2");
  return static_cast<int>(it - names.begin());
}

FractionalSurface<4>::Params Broadcast(const FosmcParams& p) {
  // Joint i's gains act on both its angle (y_i) and its velocity (y_{i+2}).
  const auto four = [](const Vec2& v) { return Vec4(v[0], v[1], v[0], v[1]); };
  return {four(p.alpha), four(p.beta), four(p.kr), p.mu, p.variant, p.derivative_form,
          p.integral_form, p.fractional};
}

}  // namespace

Kfosmc::Kfosmc(const FosmcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
               double period, double regularization, std::optional<Vec2> torque_limit,
               const std::string& where)
    : params_(params),
      model_(std::move(model)),
      regularization_(regularization),
      torque_limit_(torque_limit),
      surface_(params.Surface(), period) {
  KOOPCTL_DEMAND(model_ != nullptr);
  const char* states[] = {"q1", "q2", "dq1", "dq2"};
  for (int i = 0; i < 4; ++i) state_index_[i] = IndexOf(model_->state_names(), states[i], where, "state");
  KOOPCTL_THROW_UNLESS(model_->state_dim() == 4, where << ": the Koopman model has "
                                                       << model_->state_dim() << " states; expected 4");
  input_index_[0] = IndexOf(model_->input_names(), "tau1", where, "input");
  input_index_[1] = IndexOf(model_->input_names(), "tau2", where, "input");
  KOOPCTL_THROW_UNLESS(model_->input_dim() == 2, where << ": the Koopman model has "
                                                       << model_->input_dim() << " inputs; expected 2");
  if (model_->delay() > 0) {
    const double ratio = model_->dt() / period;
    stride_ = std::lround(ratio);
    KOOPCTL_THROW_UNLESS(stride_ >= 1 && std::abs(ratio - stride_) < 1e-9 * ratio,
                         where << ": a delay model's sample time " << model_->dt()
                               << " s must be a whole number of control periods (" << period << " s)");
  }
}

Vec2 Kfosmc::Compute(const ControlInput& in) {
  const Vec2 e = in.q_ref - in.q;
  const Vec2 de = in.dq_ref - in.dq;
  const Vec2 v = in.ddq_ref + surface_.Update(e, de, de);  // desired q̈

  const Vec4 measured(in.q[0], in.q[1], in.dq[0], in.dq[1]);
  const int n = model_->state_dim();
  VectorX& x = x_;  // scratch reused across samples: no allocation per step
  x.resize(model_->augmented_dim());
  const auto place = [&](const Vec4& m, int lag) {
    for (int i = 0; i < 4; ++i) x[lag * n + state_index_[i]] = m[i];
  };
  place(measured, 0);
  if (model_->delay() > 0) {
    history_.push_back(measured);
    const size_t keep = static_cast<size_t>(model_->delay() * stride_ + 1);
    if (history_.size() > keep) history_.erase(history_.begin());
    for (int lag = 1; lag <= model_->delay(); ++lag) {
      // Before enough history exists, the oldest measurement stands in (the arm was there).
      const long back = std::min<long>(lag * stride_, static_cast<long>(history_.size()) - 1);
      place(history_[history_.size() - 1 - back], lag);
    }
  }
  model_->AffineStep(x, &f0_, &G_);
  const VectorX& f0 = f0_;
  const MatrixX& G = G_;
  const double dt = model_->dt();
  Vec2 f_hat;
  Mat2 G_hat;
  for (int r = 0; r < 2; ++r) {
    const int row = state_index_[2 + r];
    f_hat[r] = (f0[row] - in.dq[r]) / dt;
    for (int c = 0; c < 2; ++c) G_hat(r, c) = G(row, input_index_[c]) / dt;
  }
  const Mat2 normal = G_hat.transpose() * G_hat;
  const double lambda = regularization_ * 0.5 * normal.trace();
  const Vec2 tau = (normal + lambda * Mat2::Identity()).inverse() * (G_hat.transpose() * (v - f_hat));
  return torque_limit_ ? Vec2(tau.cwiseMax(-*torque_limit_).cwiseMin(*torque_limit_)) : tau;
}

void Kfosmc::Reset() {
  surface_.Reset();
  history_.clear();
}

void Kfosmc::Signals(std::span<double> out) const {
  out[0] = surface_.s()[0];
  out[1] = surface_.s()[1];
}

std::vector<std::string> Kfosmc::GainNames() const {
  std::vector<std::string> names = FosmcParams::GainNames();
  names.push_back("regularization");
  return names;
}

void Kfosmc::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  if (name == "regularization") {
    KOOPCTL_THROW_UNLESS(joint < 0, where << ".regularization: one value for both joints; no joint " << joint);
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

ModelSpaceKfosmc::ModelSpaceKfosmc(const FosmcParams& params, const Eigen::Matrix4d& K, double period)
    : K_(K), surface_(Broadcast(params), period) {}

Vec2 ModelSpaceKfosmc::Compute(const ControlInput& in) {
  const Vec4 y(in.q[0], in.q[1], in.dq[0], in.dq[1]);
  const Vec4 y_d(in.q_ref[0], in.q_ref[1], in.dq_ref[0], in.dq_ref[1]);
  const Vec4 dy_d(in.dq_ref[0], in.dq_ref[1], in.ddq_ref[0], in.ddq_ref[1]);
  const Vec4 e = y_d - y;
  // Under the law ẏ = K y + u = ẏ_d + w, so ė_k = -w; w is affine in the ė_k it is given (the
  // newest GL term of D^μ ė enters with weight 1), w(ė) = w(0) + J ė with J diagonal. Solving
  // ė = -w(ė) at each sample makes the sampled law consistent; feeding back the previous sample's
  // ė instead gives a loop gain α T^-μ ≫ 1 on this first-order model, which diverges at once.
  FractionalSurface<4> at_zero(surface_), at_one(surface_);
  const Vec4 w0 = at_zero.Update(e, Vec4::Zero(), e);
  const Vec4 J = at_one.Update(e, Vec4::Ones(), e) - w0;
  const Vec4 de = -w0.cwiseQuotient(Vec4::Ones() + J);
  u_ = dy_d - K_ * y + surface_.Update(e, de, e);  // eqs. (40)–(42), corrected unless "paper"
  return u_.head<2>();
}

void ModelSpaceKfosmc::Reset() {
  surface_.Reset();
  u_.setZero();
}

void ModelSpaceKfosmc::Signals(std::span<double> out) const {
  for (int i = 0; i < 4; ++i) out[i] = surface_.s()[i];
}

}  // namespace koopctl::control
