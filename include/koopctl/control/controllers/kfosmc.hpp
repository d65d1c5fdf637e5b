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
// It never touches the arm: zero error there says nothing about the robot (PAPER_NOTES item 4).
// It exists to reproduce the paper's figure honestly, and the report labels it so.

#include <memory>
#include <optional>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/koopman/model.hpp"

namespace koopctl::control {

class Kfosmc final : public Controller {
 public:
  /// The model's states must be q1, q2, dq1, dq2 and its inputs tau1, tau2 (any order); throws
  /// InputError naming `where` otherwise.
  Kfosmc(const FosmcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
         double period, double regularization, std::optional<Vec2> torque_limit,
         const std::string& where);

  Vec2 Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<Kfosmc>(*this); }
  std::string type() const override { return "kfosmc"; }
  std::vector<std::string> SignalNames() const override { return {"s1", "s2"}; }
  void Signals(std::span<double> out) const override;
  /// The FOSMC gains and `regularization`.
  std::vector<std::string> GainNames() const override;
  void SetGain(const std::string& name, int joint, double value, const std::string& where) override;

 private:
  FosmcParams params_;
  std::shared_ptr<const koopman::KoopmanModel> model_;
  double regularization_;
  std::optional<Vec2> torque_limit_;
  int state_index_[4];  // model state index of q1, q2, dq1, dq2
  int input_index_[2];  // model input index of tau1, tau2
  long stride_ = 1;     // control samples per model sample (delay models)
  FractionalSurface<2> surface_;
  std::vector<Vec4> history_;  // working state: measured states, newest last (delay models)
  VectorX x_, f0_;             // scratch of Compute(), sized once
  MatrixX G_;
};

class ModelSpaceKfosmc final : public Controller {
 public:
  /// `K` is 4 x 4, the lifted state y = (q1, q2, dq1, dq2) and y_d = (q_d, q̇_d).
  ModelSpaceKfosmc(const FosmcParams& params, const Eigen::Matrix4d& K, double period);

  /// The model-space input for lifted state y (in.q, in.dq) and the reference; the first two
  /// entries are returned, all four by LastInput().
  Vec2 Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override {
    return std::make_unique<ModelSpaceKfosmc>(*this);
  }
  std::string type() const override { return "kfosmc"; }
  std::vector<std::string> SignalNames() const override { return {"s1", "s2", "s3", "s4"}; }
  void Signals(std::span<double> out) const override;

  const Eigen::Matrix4d& K() const { return K_; }
  const Vec4& LastInput() const { return u_; }

 private:
  Eigen::Matrix4d K_;
  FractionalSurface<4> surface_;
  Vec4 u_ = Vec4::Zero();
};

}  // namespace koopctl::control
