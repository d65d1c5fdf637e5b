#include "koopctl/control/controllers/pid.hpp"

#include "koopctl/core/error.hpp"

namespace koopctl::control {

void PidParams::Validate(const std::string& where) const {
  for (int i = 0; i < 2; ++i) {
    KOOPCTL_THROW_UNLESS(std::isfinite(kp[i]) && kp[i] >= 0,
                         where << ".kp[" << i << "]: expected a finite gain >= 0, got " << kp[i]);
    KOOPCTL_THROW_UNLESS(std::isfinite(ki[i]) && ki[i] >= 0,
                         where << ".ki[" << i << "]: expected a finite gain >= 0, got " << ki[i]);
    KOOPCTL_THROW_UNLESS(std::isfinite(kd[i]) && kd[i] >= 0,
                         where << ".kd[" << i << "]: expected a finite gain >= 0, got " << kd[i]);
    if (integral_limit) {
      KOOPCTL_THROW_UNLESS((*integral_limit)[i] > 0, where << ".integral_limit[" << i
                                                         << "]: expected a limit > 0, got "
                                                         << (*integral_limit)[i]);
    }
  }
}

Pid::Pid(const PidParams& params, std::shared_ptr<const model::ManipulatorPlant> nominal)
    : params_(params), nominal_(std::move(nominal)) {
  KOOPCTL_DEMAND(params_.output == PidParams::Output::kTorque || nominal_ != nullptr);
}

Vec2 Pid::Compute(const ControlInput& in) {
  const Vec2 e = in.q_ref - in.q;
  const Vec2 de = in.dq_ref - in.dq;
  if (started_) integral_ += 0.5 * (in.t - t_prev_) * (e + e_prev_);
  if (params_.integral_limit) {
    integral_ = integral_.cwiseMax(-*params_.integral_limit).cwiseMin(*params_.integral_limit);
  }
  started_ = true;
  t_prev_ = in.t;
  e_prev_ = e;
  const Vec2 u = params_.kp.cwiseProduct(e) + params_.ki.cwiseProduct(integral_) +
                 params_.kd.cwiseProduct(de);
  if (params_.output == PidParams::Output::kTorque) return u;
  return nominal_->MassMatrix(in.q) * u;
}

void Pid::Reset() {
  started_ = false;
  t_prev_ = 0;
  e_prev_.setZero();
  integral_.setZero();
}

void Pid::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  PidParams p = params_;
  if (name == "kp") {
    SetJointGain(p.kp, joint, value);
  } else if (name == "ki") {
    SetJointGain(p.ki, joint, value);
  } else if (name == "kd") {
    SetJointGain(p.kd, joint, value);
  } else {
    Controller::SetGain(name, joint, value, where);
  }
  p.Validate(where);
  params_ = p;
}

std::unique_ptr<Controller> Pid::Clone() const { return std::make_unique<Pid>(*this); }

}  // namespace koopctl::control
