#pragma once
// Koopman-based FOSMC (seed paper section 7), in two modes.
//
// Kfosmc (mode "arm", the default) drives the real arm. The FOSMC law of fosmc.hpp asks for the
// joint acceleration v = q̈_d + w (fractional_surface.hpp); the identified Koopman model, not an
// analytic M, h, G, says which torque gives it. Its one-step prediction over its sample time Δ is
// affine in the torque, x⁺ = f0(x) + G(x) τ (exact for EDMDc with input-product terms), so
//   q̈ ≈ (q̇⁺ - q̇) / Δ = f̂(x) + Ĝ(x) τ,   f̂ = (f0_q̇ - q̇) / Δ,   Ĝ = G_q̇ / Δ,
//   τ = (ĜᵀĜ + λ I)⁻¹ Ĝᵀ (v - f̂),  λ = regularization · trace(ĜᵀĜ) / 2,
// regularized where Ĝ is ill-conditioned, and clamped to ±torque_limit when one is set. The
// closed loop is simulated on the true nonlinear arm.
// Delay-embedded models read past states Δ apart from the controller's own history (Δ must then
// be a whole number of control periods).
//
// ModelSpaceKfosmc (mode "model_space") is the paper's eqs. (34)–(42) as printed: it drives the
// linear model dy/dt = K y + u (the paper's K used as a continuous-time generator, u on every
// lifted state) with s_k = e_k + α D^μ e_k + β D^-μ e_k and
//   u = ẏ_d - K y + w,  w from the surface with r = e_k and ė_k = -w solved at each sample.
// It never touches the arm: zero error there says nothing about the robot (docs/paper_notes.md item 4).
// It exists to reproduce the paper's figure honestly, and the report labels it so.

#include <memory>
#include <optional>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/model/linear_plant.hpp"

namespace koopctl::control {

class Kfosmc final : public Controller {
 public:
  /// `params` sized to the N joints. The model's states must be q1..qN, dq1..dqN and its inputs
  /// tau1..tauN (any order); throws InputError naming `where` otherwise.
  Kfosmc(const FosmcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
         double period, double regularization, std::optional<JointVec> torque_limit,
         const std::string& where);

  JointVec Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<Kfosmc>(*this); }
  std::string type() const override { return "kfosmc"; }
  std::vector<std::string> SignalNames() const override;
  void Signals(std::span<double> out) const override;
  std::string Note() const override { return FractionalSurface::Caveat(surface_.params()); }
  /// The FOSMC gains and `regularization`.
  std::vector<std::string> GainNames() const override;
  void SetGain(const std::string& name, int joint, double value, const std::string& where) override;

 private:
  FosmcParams params_;
  std::shared_ptr<const koopman::KoopmanModel> model_;
  double regularization_;
  std::optional<JointVec> torque_limit_;
  int joints_;
  std::vector<int> state_index_;  // model state index of q1..qN, dq1..dqN
  std::vector<int> input_index_;  // model input index of tau1..tauN
  long stride_ = 1;     // control samples per model sample (delay models)
  FractionalSurface surface_;
  std::vector<StateVec> history_;  // working state: measured states, newest last (delay models)
  VectorX x_, f0_;                 // scratch of Compute(), sized once
  MatrixX G_;
};

class ModelSpaceKfosmc final : public Controller {
 public:
  /// `model` is dy/dt = K y + u over y = (q1..qN, dq1..dqN), with y_d = (q_d, q̇_d); `params`
  /// sized to the N joints.
  ModelSpaceKfosmc(const FosmcParams& params, model::LinearPlant model, double period);

  /// The model-space input u (2N entries, one per state of the model) for state y = (in.q, in.dq)
  /// and the reference.
  JointVec Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override {
    return std::make_unique<ModelSpaceKfosmc>(*this);
  }
  std::string type() const override { return "kfosmc"; }
  std::vector<std::string> SignalNames() const override;
  void Signals(std::span<double> out) const override;
  std::string Note() const override;
  const model::LinearPlant* LinearModel() const override { return &model_; }
  /// The FOSMC gains, per joint (joint i's gains act on y_i and y_{i+N}).
  std::vector<std::string> GainNames() const override { return FosmcParams::GainNames(); }
  void SetGain(const std::string& name, int joint, double value, const std::string& where) override;

 private:
  FosmcParams params_;  // sized to the N joints
  model::LinearPlant model_;
  FractionalSurface surface_;
};

}  // namespace koopctl::control
