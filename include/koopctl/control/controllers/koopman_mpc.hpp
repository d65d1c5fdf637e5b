#pragma once
// Koopman MPC: linear model predictive control in the lifted space of a Koopman model (Korda &
// Mezić, "Linear predictors for nonlinear dynamical systems: Koopman operator meets model
// predictive control", Automatica 2018).
//
// The model z⁺ = A z + B u, x = C z (EDMDc without input_product terms: φ(x, u) = u) is held over
// the MPC period T_p = k Δ (k model samples of Δ = dt, input held): A_p = A^k, B_p = Σ_{i<k} A^i B.
// At each update, every T_p / T control samples (zero-order hold in between), the measured state
// is lifted, z_0 = ψ(x), and over the horizon N_p
//
//   min_U  Σ_{j=1}^{N_p} (y_j - r_j)ᵀ Q (y_j - r_j) + Σ_{j=0}^{N_p-1} u_jᵀ R u_j + (u_j - u_{j-1})ᵀ R_Δ (u_j - u_{j-1})
//   s.t.   u_lo <= u_j <= u_hi,   q_lo <= q_j <= q_hi (when output_bounds are given)
//
// with y_j = (q_j, q̇_j) = C z_j, r_j the reference at t + j T_p (previewed, ControlInput::preview)
// and u_{-1} the input applied before. Condensed to the inputs (Y = Φ z_0 + Γ U) the QP is
//   min ½ Uᵀ H U + gᵀ U,  H = Γᵀ Q̄ Γ + R̄ + Dᵀ R̄_Δ D  (constant: formed once, when built or a gain
//   changes),  g = Γᵀ Q̄ (Φ z_0 - R̄ef) - [R_Δ u_{-1}; 0]   (per update: O(N_p m p) work),
// whose size N_p m does not depend on the lift dimension p. The QP is convex, so a point meeting
// its KKT conditions is its solution, exactly; each update first tries such points in closed form
// (Cholesky of H, factored once): the unconstrained optimum -H⁻¹ g when it meets every bound, else
// the equality-constrained optimum of two guessed active sets (the bounds the shifted previous plan
// holds; those the unconstrained optimum violates), accepted only when primal and dual feasible.
// Otherwise ALGLIB's minqp solves it (QuickQP for box constraints; DENSE-IPM once output bounds add
// general linear constraints), warm-started from the previous solution shifted by one period (the
// IPM ignores the starting point). A solve that fails or reaches its iteration limit falls back to
// that shifted solution (always within the input bounds), and is counted.
//
// The time of each whole update (lift, linear term, solve) is kept for RunReport(), on the steady
// clock (wall time) and on the thread's CPU clock (what the update costs when the core is not
// shared); they appear only under its `timing` key.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/koopman/model.hpp"

namespace koopctl::control {

/// Per-joint bounds lower <= upper (one number for every joint, or one per joint).
struct MpcBounds {
  JointVec lower = JointVec::Zero(1), upper = JointVec::Zero(1);
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("lower", &lower, "lower bound per joint").Required());
    a->Visit(schema::Nvp("upper", &upper, "upper bound per joint (>= lower)").Required());
  }
  /// Throws InputError "where.lower[i]: ... greater than upper" when a lower bound exceeds its upper.
  void Validate(const std::string& where) const;
};

enum class MpcSolver { kAuto, kQuickQp, kBleic, kDenseAul, kDenseIpm };
inline std::span<const schema::Choice<MpcSolver>> Choices(MpcSolver) {
  static constexpr schema::Choice<MpcSolver> kNames[] = {{MpcSolver::kAuto, "auto"},
                                                         {MpcSolver::kQuickQp, "quickqp"},
                                                         {MpcSolver::kBleic, "bleic"},
                                                         {MpcSolver::kDenseAul, "dense_aul"},
                                                         {MpcSolver::kDenseIpm, "dense_ipm"}};
  return kNames;
}

struct KoopmanMpcParams {
  long horizon = 20;
  std::optional<double> period;  ///< absent: the model's sample time
  JointVec q = JointVec::Constant(1, 1e4), q_velocity = JointVec::Zero(1);
  JointVec r = JointVec::Constant(1, 1e-4), r_delta = JointVec::Zero(1);
  std::optional<MpcBounds> input_bounds, output_bounds;
  MpcSolver solver = MpcSolver::kAuto;
  long max_iterations = 100;
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("horizon", &horizon, "prediction horizon N_p [MPC periods]").In(Range::Closed(1, 1000)));
    a->Visit(Nvp("period", &period, "MPC update period [s], a multiple of the control period and of the "
                                    "model's sample time; absent: the model's")
                 .In(Range::Positive()));
    a->Visit(Nvp("q", &q, "weight on the joint-angle error per joint [1/rad²]").In(Range::NonNegative()));
    a->Visit(Nvp("q_velocity", &q_velocity, "weight on the joint-velocity error per joint").In(Range::NonNegative()));
    a->Visit(Nvp("r", &r, "weight on the torque per joint [1/(N·m)²]").In(Range::NonNegative()));
    a->Visit(Nvp("r_delta", &r_delta, "weight on the torque change per MPC period, per joint").In(Range::NonNegative()));
    a->Visit(Nvp("input_bounds", &input_bounds, "torque bounds [N·m]; absent: ± the plant's torque limit (none without one)"));
    a->Visit(Nvp("output_bounds", &output_bounds, "joint-angle bounds [rad] over the horizon; absent: none"));
    a->Visit(Nvp("solver", &solver, "ALGLIB minqp algorithm; auto: quickqp for box bounds, dense_ipm with output bounds"));
    a->Visit(Nvp("max_iterations", &max_iterations, "solver iteration limit per update (then the fallback)")
                 .In(Range::Closed(1, 1e6)));
  }
  /// Throws InputError naming the key: a joint whose r and r_delta are both 0 (the QP would be
  /// singular where the tracking term does not reach), or bounds with lower > upper.
  void Validate(const std::string& where) const;
  /// The weights SetGain changes: q, q_velocity, r, r_delta.
  static std::vector<std::string> GainNames() { return {"q", "q_velocity", "r", "r_delta"}; }
};

/// The real-time record of a run (RunReport): kept per update.
struct MpcStats {
  std::vector<double> solve_seconds;  ///< wall time of each update's solve (steady clock)
  std::vector<double> solve_cpu_seconds;  ///< the same on the thread's CPU clock: without preemption
  long updates = 0, fallbacks = 0, iteration_limit = 0, solver_failures = 0;
  long unconstrained = 0;  ///< updates whose unconstrained optimum met every bound (no solver run)
  long active_set = 0;     ///< updates settled by a guessed active set that met the KKT conditions (no solver run)
  long iterations_total = 0, iterations_max = 0;
};

class KoopmanMpc final : public Controller {
 public:
  /// `params` sized to the plant's N joints (ResolveJointFields) with input_bounds resolved (the
  /// factory fills them from the plant). The model's states must be q1..qN, dq1..dqN, its inputs
  /// tau1..tauN (any order), with no input_product terms and no delay. `control_period` T; `period`
  /// (params.period or the model's dt) must be a whole multiple of T and of the model's dt.
  /// `t_final` sizes the per-update record. Throws InputError naming `where` otherwise.
  KoopmanMpc(const KoopmanMpcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
             double control_period, double t_final, const std::string& where);
  KoopmanMpc(const KoopmanMpc& other);
  KoopmanMpc& operator=(const KoopmanMpc&) = delete;
  ~KoopmanMpc() override;

  JointVec Compute(const ControlInput& in) override;
  void Reset() override;
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<KoopmanMpc>(*this); }
  std::string type() const override { return "koopman_mpc"; }
  std::string Note() const override;
  std::vector<std::string> GainNames() const override { return KoopmanMpcParams::GainNames(); }
  void SetGain(const std::string& name, int joint, double value, const std::string& where) override;
  Json RunReport() const override;

  const KoopmanMpcParams& params() const { return params_; }
  const MpcStats& stats() const { return stats_; }
  /// The condensed Hessian H (N_p m x N_p m), for tests.
  const MatrixX& hessian() const;
  /// The last update's solution U = (u_0, ..., u_{N_p-1}), stacked.
  const VectorX& plan() const;
  /// Control samples per MPC update.
  long stride() const { return stride_; }

 private:
  struct Qp;  // the condensed QP and the ALGLIB solver state (koopman_mpc.cpp)
  void Condense();  // (re)forms everything that depends on the weights only
  void Solve(const ControlInput& in);  // one update: the steps below, timed
  void SetLinearTerm(const ControlInput& in);  // the lift, the reference over the horizon, g, the warm start
  bool SettleByKkt();  // the closed form or a guessed active set, when the KKT conditions hold
  void SolveWithMinqp(long* its, int* code);  // ALGLIB's minqp from the warm start
  bool TryActiveSet();  // the guessed active set's optimum, if it meets the KKT conditions
  bool OutputsWithinBounds(const VectorX& U);  // true without output bounds

  KoopmanMpcParams params_;
  std::shared_ptr<const koopman::KoopmanModel> model_;
  std::string where_;
  int joints_;
  double period_;
  long stride_;
  std::vector<int> state_index_, input_index_;
  std::unique_ptr<Qp> qp_;
  // Working state.
  long sample_ = 0;
  JointVec u_applied_;
  MpcStats stats_;
};

}  // namespace koopctl::control
