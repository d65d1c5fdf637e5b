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
  fractional.Validate();
}

Fosmc::Fosmc(const FosmcParams& params, std::shared_ptr<const model::ManipulatorPlant> nominal,
             double period)
    : params_(params), nominal_(std::move(nominal)), period_(period) {
  KOOPCTL_DEMAND(nominal_ != nullptr);
  const double mu = params_.mu;
  using fractional::Form;
  // Initial-value subtraction (the Caputo form) is done here, so the operators are all RL.
  d_mu_e_ = fractional::MakeOperator(mu, period_, 2, Form::kRiemannLiouville, params_.fractional);
  d_mu_de_ = fractional::MakeOperator(mu, period_, 2, Form::kRiemannLiouville, params_.fractional);
  i_mu_e_ = fractional::MakeOperator(-mu, period_, 2, Form::kRiemannLiouville, params_.fractional);
  d_1mmu_e_ =
      fractional::MakeOperator(1 - mu, period_, 2, Form::kRiemannLiouville, params_.fractional);
}

Fosmc::Fosmc(const Fosmc& other)
    : params_(other.params_),
      nominal_(other.nominal_),
      period_(other.period_),
      d_mu_e_(other.d_mu_e_->Clone()),
      d_mu_de_(other.d_mu_de_->Clone()),
      i_mu_e_(other.i_mu_e_->Clone()),
      d_1mmu_e_(other.d_1mmu_e_->Clone()),
      started_(other.started_),
      e0_(other.e0_),
      de0_(other.de0_),
      s_(other.s_) {}

Vec2 Fosmc::Compute(const ControlInput& in) {
  const Vec2 e = in.q_ref - in.q;
  const Vec2 de = in.dq_ref - in.dq;
  if (!started_) {
    e0_ = e;
    de0_ = de;
    started_ = true;
  }
  using fractional::Form;
  const bool caputo_d = params_.derivative_form == Form::kCaputo;
  const bool caputo_i = params_.integral_form == Form::kCaputo;
  const Vec2 e_d = caputo_d ? Vec2(e - e0_) : e;
  const Vec2 de_d = caputo_d ? Vec2(de - de0_) : de;
  const Vec2 e_i = caputo_i ? Vec2(e - e0_) : e;

  const auto push = [](fractional::FractionalOperator& op, const Vec2& f) {
    Vec2 out;
    op.Push(std::span<const double>(f.data(), 2), std::span<double>(out.data(), 2));
    return out;
  };
  const Vec2 d_mu_e = push(*d_mu_e_, e_d);
  const Vec2 d_mu_de = push(*d_mu_de_, de_d);
  const Vec2 i_mu_e = push(*i_mu_e_, e_i);
  const Vec2 d_1mmu_e = push(*d_1mmu_e_, e_d);

  const Vec2& a = params_.alpha;
  const Vec2& b = params_.beta;
  s_ = de + a.cwiseProduct(d_mu_e) + b.cwiseProduct(i_mu_e);  // eq. (8)
  Vec2 v;
  if (params_.variant == FosmcParams::Variant::kCorrected) {
    v = in.ddq_ref + a.cwiseProduct(d_mu_de) + b.cwiseProduct(d_1mmu_e);
  } else {  // eq. (12) as printed: spurious factors μ and the sign of the β term
    v = in.ddq_ref + params_.mu * a.cwiseProduct(d_mu_de) - params_.mu * b.cwiseProduct(d_1mmu_e);
  }
  v += params_.kr.cwiseProduct(s_);  // eqs. (13)–(14)
  return nominal_->InverseDynamics(in.q, in.dq, v);
}

void Fosmc::Reset() {
  d_mu_e_->Reset();
  d_mu_de_->Reset();
  i_mu_e_->Reset();
  d_1mmu_e_->Reset();
  started_ = false;
  e0_.setZero();
  de0_.setZero();
  s_.setZero();
}

std::unique_ptr<Controller> Fosmc::Clone() const { return std::make_unique<Fosmc>(*this); }

void Fosmc::Signals(std::span<double> out) const {
  out[0] = s_[0];
  out[1] = s_[1];
}

}  // namespace koopctl::control
