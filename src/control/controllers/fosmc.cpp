#include "koopctl/control/controllers/fosmc.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::control {

void FosmcParams::Validate(const std::string& where) const {
  for (int i = 0; i < 2; ++i) {
    KOOPCTL_THROW_UNLESS(std::isfinite(alpha[i]) && alpha[i] >= 0,
                         where << ".alpha[" << i << "]: expected a finite value >= 0, got " << alpha[i]);
    KOOPCTL_THROW_UNLESS(std::isfinite(beta[i]) && beta[i] >= 0,
                         where << ".beta[" << i << "]: expected a finite value >= 0, got " << beta[i]);
    KOOPCTL_THROW_UNLESS(std::isfinite(kr[i]) && kr[i] > 0,
                         where << ".kr[" << i << "]: expected a finite value > 0, got " << kr[i]);
  }
  KOOPCTL_THROW_UNLESS(mu > 0 && mu < 1, where << ".mu: expected a value in (0, 1), got " << mu);
  fractional.Validate(where + ".fractional");
}

bool FosmcParams::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  if (name == "alpha") {
    SetJointGain(alpha, joint, value);
  } else if (name == "beta") {
    SetJointGain(beta, joint, value);
  } else if (name == "kr") {
    SetJointGain(kr, joint, value);
  } else if (name == "mu") {
    KOOPCTL_THROW_UNLESS(joint < 0, where << ".mu: one order for both joints; no joint " << joint);
    mu = value;
  } else {
    return false;
  }
  return true;
}

Fosmc::Fosmc(const FosmcParams& params, std::shared_ptr<const model::ManipulatorPlant> nominal,
             double period)
    : params_(params), nominal_(std::move(nominal)), surface_(params.Surface(), period) {
  KOOPCTL_DEMAND(nominal_ != nullptr);
}

Vec2 Fosmc::Compute(const ControlInput& in) {
  const Vec2 e = in.q_ref - in.q;
  const Vec2 de = in.dq_ref - in.dq;
  const Vec2 v = in.ddq_ref + surface_.Update(e, de, de);  // desired q̈, eqs. (12)–(14)
  return nominal_->InverseDynamics(in.q, in.dq, v);
}

void Fosmc::Reset() { surface_.Reset(); }

void Fosmc::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  FosmcParams p = params_;
  if (!p.SetGain(name, joint, value, where)) Controller::SetGain(name, joint, value, where);
  p.Validate(where);
  surface_.SetParams(p.Surface());
  params_ = p;
}

std::unique_ptr<Controller> Fosmc::Clone() const { return std::make_unique<Fosmc>(*this); }

void Fosmc::Signals(std::span<double> out) const {
  out[0] = surface_.s()[0];
  out[1] = surface_.s()[1];
}

}  // namespace koopctl::control
