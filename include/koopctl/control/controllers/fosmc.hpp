#pragma once
// Fractional-order sliding-mode control (seed paper section 4), acceleration-level law mapped to
// torque through the controller's nominal model M̂, ĥ, Ĝ, F̂:
//
//   e = q_d - q,  ė = q̇_d - q̇
//   s = ė + α D^μ e + β D^-μ e                                            (eq. 8)
//   corrected (default, PAPER_NOTES item 3):
//     v = q̈_d + α D^(1+μ) e + β D^(1-μ) e + K_r s,   D^(1+μ) e := D^μ ė (measured velocities)
//   paper (eqs. 9–14 as printed):
//     v = q̈_d + α μ D^(1+μ) e - β μ D^(1-μ) e + K_r s
//   τ = M̂(q) v + ĥ(q, q̇) + Ĝ(q) + F̂(q̇)
//
// With the corrected law and an exact nominal model, ṡ = -K_r s. The operators are Grünwald–
// Letnikov sums sampled at the control period. `form` chooses, per group, whether an operator acts
// on the signal itself (Riemann–Liouville) or on its deviation from the first sample (Caputo):
// the derivative group (the positive orders D^μ e, D^μ ė and D^(1-μ) e) and the integral group
// (D^-μ e). The form decides the outcome (the table in PAPER_NOTES): an RL derivative of
// e(0) ≠ 0 is singular at t = 0 (D^a c = c t^-a / Γ(1-a)); a Caputo integral loses its action on
// the initial error. Default: Caputo derivatives, RL integral.

#include <memory>

#include "koopctl/control/controller.hpp"
#include "koopctl/control/fractional_surface.hpp"
#include "koopctl/fractional/operator.hpp"
#include "koopctl/model/manipulator_plant.hpp"

namespace koopctl::control {

struct FosmcParams {
  Vec2 alpha = Vec2::Constant(10), beta = Vec2::Constant(5), kr = Vec2::Constant(10);
  double mu = 0.75;  ///< in (0, 1)
  using Variant = SurfaceVariant;
  Variant variant = Variant::kCorrected;
  fractional::Form derivative_form = fractional::Form::kCaputo;
  fractional::Form integral_form = fractional::Form::kRiemannLiouville;
  /// Fast by default: over the paper's 5 s run at T = 0.1 ms its trajectory stays within 1e-6 rad
  /// of the exact operators' (tests/control/fosmc_fast_test.cpp) at near-constant cost per step.
  fractional::OperatorOptions fractional{.method = fractional::Method::kFast};
  void Validate(const std::string& where) const;
  /// The gains of the law, as Controller::GainNames().
  static std::vector<std::string> GainNames() { return {"alpha", "beta", "kr", "mu"}; }
  /// Sets one of GainNames() (joint < 0: both joints; mu is scalar); false for any other name.
  /// Throws InputError naming `where` for a joint given to mu.
  bool SetGain(const std::string& name, int joint, double value, const std::string& where);
  FractionalSurface<2>::Params Surface() const {
    return {alpha, beta, kr, mu, variant, derivative_form, integral_form, fractional};
  }
};

class Fosmc final : public Controller {
 public:
  /// `period` is the control period T, the step of the GL sums.
  Fosmc(const FosmcParams& params, std::shared_ptr<const model::ManipulatorPlant> nominal,
        double period);

  Vec2 Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override;
  std::string type() const override { return "fosmc"; }
  std::vector<std::string> SignalNames() const override { return {"s1", "s2"}; }
  void Signals(std::span<double> out) const override;
  std::vector<std::string> GainNames() const override { return FosmcParams::GainNames(); }
  void SetGain(const std::string& name, int joint, double value, const std::string& where) override;
  const FosmcParams& params() const { return params_; }

 private:
  FosmcParams params_;
  std::shared_ptr<const model::ManipulatorPlant> nominal_;
  FractionalSurface<2> surface_;  // working state: the fractional histories
};

}  // namespace koopctl::control
