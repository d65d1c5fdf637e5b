#include "koopctl/control/controllers/koopman_mpc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <fstream>

#include "koopctl/app/tune.hpp"
#include "koopctl/control/factory.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/model/two_link_arm.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::control {
namespace {

// A coupled, lightly damped linear 2-joint system x = (q1, q2, dq1, dq2), x⁺ = A x + B u, and its
// exact Koopman model (identity lift, C = I).
struct LinearArm {
  double dt = 0.01;
  MatrixX A = MatrixX::Identity(4, 4), B = MatrixX::Zero(4, 2);
  LinearArm() {
    A(0, 2) = A(1, 3) = dt;
    A(2, 0) = -0.3 * dt;
    A(2, 1) = 0.1 * dt;
    A(3, 0) = 0.2 * dt;
    A(2, 2) = 1 - 0.05 * dt;
    A(3, 3) = 1 - 0.02 * dt;
    A(2, 3) = 0.04 * dt;
    B(0, 0) = 0.5 * dt * dt;
    B(1, 1) = 0.4 * dt * dt;
    B(2, 0) = dt;
    B(2, 1) = -0.3 * dt;
    B(3, 0) = 0.2 * dt;
    B(3, 1) = 0.8 * dt;
  }
  std::shared_ptr<const koopman::KoopmanModel> Model() const {
    // The model's inputs in the reverse order of the joints: the controller must map them.
    MatrixX Bm(4, 2);
    Bm << B.col(1), B.col(0);
    return std::make_shared<const koopman::KoopmanModel>(
        koopman::Method::kEdmdc, dt, std::vector<std::string>{"q1", "q2", "dq1", "dq2"},
        std::vector<std::string>{"tau2", "tau1"}, koopman::DictionaryList{{{koopman::IdentitySpec{}}}}, A, Bm,
        MatrixX::Identity(4, 4));
  }
};

class SineRef final : public ReferencePreview {
 public:
  void Preview(double t, JointVec* q, JointVec* dq) const override {
    *q = Vec2(0.8 * std::sin(3 * t), 0.5 * std::cos(2 * t) - 0.2);
    *dq = Vec2(2.4 * std::cos(3 * t), -1.0 * std::sin(2 * t));
  }
};

KoopmanMpcParams Weights() {
  KoopmanMpcParams p;
  p.horizon = 12;
  p.q = Vec2(100, 40);
  p.q_velocity = Vec2(1, 2);
  p.r = Vec2(0.01, 0.03);
  p.r_delta = Vec2(0.2, 0.05);
  return p;
}

// The first move of the finite-horizon LQ tracking problem, by a backward Riccati recursion on the
// state augmented with the previous input, s = (x, u_{-1}):
//   min Σ_{k=1}^{N} (x_k - r_k)ᵀ Q (x_k - r_k) + Σ_{k=0}^{N-1} u_kᵀ R u_k + (u_k - u_{k-1})ᵀ Rd (u_k - u_{k-1}).
// Independent of the controller's condensing: no stacked prediction, no QP.
Vec2 RiccatiFirstMove(const MatrixX& A, const MatrixX& B, const VectorX& qdiag, const Vec2& r, const Vec2& rd,
                      const std::vector<VectorX>& refs, const VectorX& x0, const Vec2& u_prev) {
  const int n = 4, m = 2, N = static_cast<int>(refs.size()) - 1;  // refs[k], k = 1..N
  MatrixX Ab = MatrixX::Zero(n + m, n + m), Bb = MatrixX::Zero(n + m, m), E = MatrixX::Zero(m, n + m);
  Ab.topLeftCorner(n, n) = A;
  Bb.topRows(n) = B;
  Bb.bottomRows(m) = MatrixX::Identity(m, m);
  E.rightCols(m) = MatrixX::Identity(m, m);
  const MatrixX Q = qdiag.asDiagonal(), R = r.asDiagonal(), Rd = rd.asDiagonal();
  const auto M = [&] {
    MatrixX out = MatrixX::Zero(n + m, n + m);
    out.topLeftCorner(n, n) = Q;
    return out;
  }();
  const auto mvec = [&](int k) {
    VectorX out = VectorX::Zero(n + m);
    out.head(n) = Q * refs[static_cast<size_t>(k)];
    return out;
  };
  // V_k(s) = sᵀ P s + 2 pᵀ s + const.
  MatrixX P = M;
  VectorX p = -mvec(N);
  for (int k = N - 1; k >= 0; --k) {
    const MatrixX Huu = R + Rd + Bb.transpose() * P * Bb;
    const MatrixX Hus = Bb.transpose() * P * Ab - Rd * E;
    const VectorX hu = Bb.transpose() * p;
    if (k == 0) {
      VectorX s0(n + m);
      s0 << x0, u_prev;
      return Vec2(-Huu.ldlt().solve(Hus * s0 + hu));
    }
    const MatrixX K = Huu.ldlt().solve(Hus);
    const VectorX kff = Huu.ldlt().solve(hu);
    P = Ab.transpose() * P * Ab + E.transpose() * Rd * E + M - Hus.transpose() * K;
    P = 0.5 * (P + P.transpose());
    p = Ab.transpose() * p - mvec(k) - Hus.transpose() * kff;
  }
  return Vec2::Zero();
}

ControlInput At(double t, const Vec2& q, const Vec2& dq, const ReferencePreview* preview) {
  ControlInput in{t, q, dq, Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), preview};
  preview->Preview(t, &in.q_ref, &in.dq_ref);
  return in;
}

// Koopman MPC on an exact linear model with no constraint active is finite-horizon LQ tracking:
// its first move is the Riccati solution, at each of several updates (u_{-1} nonzero after the first).
void ExpectFirstMovesAreLq(long held) {
  const LinearArm arm;
  KoopmanMpcParams params = Weights();
  params.period = held * arm.dt;
  const double T = arm.dt / 2;  // control period: the MPC updates every 2 held samples
  KoopmanMpc mpc(params, arm.Model(), T, 1.0, "p.json: controllers.mpc");
  ASSERT_EQ(mpc.stride(), 2 * held);
  // The prediction over one MPC period, formed here independently: A^held, Σ A^i B.
  MatrixX Ap = MatrixX::Identity(4, 4), Bp = MatrixX::Zero(4, 2);
  for (long i = 0; i < held; ++i) {
    Bp += Ap * arm.B;
    Ap = arm.A * Ap;
  }
  const SineRef ref;
  VectorX x(4);
  x << 0.3, -0.2, 0.5, 0.1;
  Vec2 u_prev = Vec2::Zero();
  VectorX qdiag(4);
  qdiag << params.q, params.q_velocity;
  for (int update = 0; update < 4; ++update) {
    const double t = update * *params.period;
    std::vector<VectorX> refs(static_cast<size_t>(params.horizon) + 1, VectorX::Zero(4));
    for (int j = 1; j <= params.horizon; ++j) {
      JointVec rq, rdq;
      ref.Preview(t + j * *params.period, &rq, &rdq);
      refs[static_cast<size_t>(j)] << rq, rdq;
    }
    const Vec2 expected = RiccatiFirstMove(Ap, Bp, qdiag, params.r, params.r_delta, refs, x, u_prev);
    Vec2 u = Vec2::Zero();
    for (long s = 0; s < mpc.stride(); ++s) {
      const Vec2 us = mpc.Compute(At(t + s * T, x.head(2), x.tail(2), &ref));
      if (s == 0) u = us;
      EXPECT_EQ(us, u) << "held between updates";
    }
    EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-8) << "update " << update << ": " << u.transpose()
                                                          << " vs " << expected.transpose();
    EXPECT_GT(u.norm(), 1e-3);  // a real move, not a trivial zero
    x = Ap * x + Bp * u;
    u_prev = u;
  }
  EXPECT_EQ(mpc.stats().updates, 4);
  EXPECT_EQ(mpc.stats().fallbacks, 0);
  // No bound: each update is settled by the unconstrained optimum -H⁻¹ g, without the solver.
  EXPECT_EQ(mpc.stats().unconstrained, 4);
  EXPECT_EQ(mpc.stats().iterations_total, 0);
}

TEST(KoopmanMpcTest, FirstMoveIsTheFiniteHorizonLqSolution) { ExpectFirstMovesAreLq(1); }

TEST(KoopmanMpcTest, PeriodOfSeveralModelSamplesHoldsTheInput) { ExpectFirstMovesAreLq(3); }

// With tight input bounds the constraints are active, and every applied input lies within them.
TEST(KoopmanMpcTest, AppliedInputsStayWithinActiveBounds) {
  const LinearArm arm;
  for (const MpcSolver solver : {MpcSolver::kQuickQp, MpcSolver::kBleic, MpcSolver::kDenseAul, MpcSolver::kDenseIpm}) {
    SCOPED_TRACE(schema::ToName(solver));
    KoopmanMpcParams params = Weights();
    params.solver = solver;
    params.input_bounds = MpcBounds{Vec2(-0.8, -0.5), Vec2(0.6, 0.5)};
    KoopmanMpc mpc(params, arm.Model(), arm.dt, 1.0, "p.json: controllers.mpc");
    const SineRef ref;
    VectorX x(4);
    x << 1.0, -1.0, 0.0, 0.0;
    int at_bound = 0;
    for (int k = 0; k < 60; ++k) {
      const Vec2 u = mpc.Compute(At(k * arm.dt, x.head(2), x.tail(2), &ref));
      EXPECT_TRUE((u.array() >= params.input_bounds->lower.array()).all() &&
                  (u.array() <= params.input_bounds->upper.array()).all())
          << "k " << k << ": " << u.transpose();
      at_bound += ((u - params.input_bounds->lower).cwiseAbs().minCoeff() < 1e-9 ||
                   (u - params.input_bounds->upper).cwiseAbs().minCoeff() < 1e-9);
      x = arm.A * x + arm.B * u;
    }
    EXPECT_GT(at_bound, 10) << "the bounds should be active";
    EXPECT_EQ(mpc.stats().fallbacks, 0);
    // An update whose unconstrained optimum leaves the box goes to the solver.
    EXPECT_LE(mpc.stats().unconstrained, 60 - at_bound);
  }
}

// The QP condensed here independently (exact linear model, C = I, period = dt): H and the linear
// term g = Γᵀ Q̄ (Φ x - r̄) - [R_Δ u_prev; 0], so that a plan can be checked against the KKT conditions.
struct CondensedLq {
  MatrixX H, Gamma, Phi;
  VectorX qbar;
  CondensedLq(const LinearArm& arm, const KoopmanMpcParams& p) {
    const int N = static_cast<int>(p.horizon), n = 4, m = 2;
    Gamma = MatrixX::Zero(N * n, N * m);
    Phi = MatrixX::Zero(N * n, n);
    qbar.resize(N * n);
    MatrixX power = MatrixX::Identity(n, n);
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i <= j; ++i) {
        MatrixX lag = MatrixX::Identity(n, n);
        for (int k = 0; k < j - i; ++k) lag = arm.A * lag;
        Gamma.block(j * n, i * m, n, m) = lag * arm.B;
      }
      power = arm.A * power;
      Phi.middleRows(j * n, n) = power;
      qbar.segment(j * n, n) << p.q, p.q_velocity;
    }
    MatrixX D = MatrixX::Identity(N * m, N * m);  // input differences u_j - u_{j-1}
    for (int j = 1; j < N; ++j) D.block(j * m, (j - 1) * m, m, m) = -MatrixX::Identity(m, m);
    VectorX rbar(N * m), rdbar(N * m);
    for (int j = 0; j < N; ++j) {
      rbar.segment(j * m, m) = p.r;
      rdbar.segment(j * m, m) = p.r_delta;
    }
    H = Gamma.transpose() * qbar.asDiagonal() * Gamma + MatrixX(rbar.asDiagonal()) +
        D.transpose() * rdbar.asDiagonal() * D;
  }
  VectorX G(const VectorX& x, const VectorX& refs, const Vec2& u_prev, const Vec2& r_delta) const {
    VectorX g = Gamma.transpose() * qbar.asDiagonal() * (Phi * x - refs);
    g.head(2) -= r_delta.cwiseProduct(u_prev);
    return g;
  }
};

// With bounds active, every plan the controller returns (closed form or minqp) is the QP's
// solution: within the bounds, gradient H U + g zero on the free moves and pointing out of the box
// at the held ones. The closed-form active-set path must be exercised.
TEST(KoopmanMpcTest, PlansMeetTheKktConditionsWithActiveBounds) {
  const LinearArm arm;
  KoopmanMpcParams params = Weights();
  params.input_bounds = MpcBounds{Vec2(-0.8, -0.5), Vec2(0.6, 0.5)};
  KoopmanMpc mpc(params, arm.Model(), arm.dt, 1.0, "p.json: controllers.mpc");
  const CondensedLq lq(arm, params);
  ASSERT_LT((lq.H - mpc.hessian()).cwiseAbs().maxCoeff(), 1e-9 * lq.H.cwiseAbs().maxCoeff());
  const SineRef ref;
  VectorX x(4);
  x << 1.0, -1.0, 0.0, 0.0;
  Vec2 u_prev = Vec2::Zero();
  const int N = static_cast<int>(params.horizon);
  int held_total = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * arm.dt;
    VectorX refs(4 * N);
    for (int j = 0; j < N; ++j) {
      JointVec rq, rdq;
      ref.Preview(t + (j + 1) * arm.dt, &rq, &rdq);
      refs.segment(4 * j, 4) << rq, rdq;
    }
    const Vec2 u = mpc.Compute(At(t, x.head(2), x.tail(2), &ref));
    const VectorX& U = mpc.plan();
    const VectorX g = lq.G(x, refs, u_prev, params.r_delta);
    const VectorX grad = lq.H * U + g;
    const double tol = 1e-7 * (1 + g.cwiseAbs().maxCoeff());
    for (int i = 0; i < 2 * N; ++i) {
      const double lo = params.input_bounds->lower[i % 2], hi = params.input_bounds->upper[i % 2];
      ASSERT_GE(U[i], lo) << "k " << k << " i " << i;
      ASSERT_LE(U[i], hi) << "k " << k << " i " << i;
      if (U[i] - lo < 1e-9) {
        EXPECT_GE(grad[i], -tol) << "k " << k << " i " << i << " at the lower bound";
        ++held_total;
      } else if (hi - U[i] < 1e-9) {
        EXPECT_LE(grad[i], tol) << "k " << k << " i " << i << " at the upper bound";
        ++held_total;
      } else {
        EXPECT_LE(std::abs(grad[i]), tol) << "k " << k << " i " << i << " free";
      }
    }
    x = arm.A * x + arm.B * u;
    u_prev = u;
  }
  EXPECT_GT(held_total, 100) << "the bounds should be active";
  EXPECT_GT(mpc.stats().active_set, 0) << "the guessed active set should settle some updates";
  EXPECT_EQ(mpc.stats().fallbacks, 0);
}

// Output bounds: the joint-angle limit is kept although the reference leaves it.
TEST(KoopmanMpcTest, OutputBoundsKeepTheJointsInside) {
  const LinearArm arm;
  KoopmanMpcParams params = Weights();
  params.output_bounds = MpcBounds{Vec2(-0.4, -0.6), Vec2(0.4, 0.6)};
  KoopmanMpc mpc(params, arm.Model(), arm.dt, 1.0, "p.json: controllers.mpc");
  EXPECT_EQ(mpc.RunReport()["solver"], "dense_ipm");
  const SineRef ref;  // q1 reaches ±0.8
  VectorX x = VectorX::Zero(4);
  double q1_max = 0;
  for (int k = 0; k < 100; ++k) {
    const Vec2 u = mpc.Compute(At(k * arm.dt, x.head(2), x.tail(2), &ref));
    x = arm.A * x + arm.B * u;
    q1_max = std::max(q1_max, std::abs(x[0]));
  }
  EXPECT_LE(q1_max, 0.4 + 1e-6);
  EXPECT_GT(q1_max, 0.39) << "the bound should be reached";
}

// Without a preview, the reference is extrapolated from q_d, q̇_d, q̈_d: exact for a parabola.
TEST(KoopmanMpcTest, ExtrapolatesTheReferenceWithoutPreview) {
  class Parabola final : public ReferencePreview {
   public:
    void Preview(double t, JointVec* q, JointVec* dq) const override {
      *q = Vec2(0.1 + 0.5 * t - 0.7 * t * t, -0.3 * t + 0.2 * t * t);
      *dq = Vec2(0.5 - 1.4 * t, -0.3 + 0.4 * t);
    }
  } parabola;
  const LinearArm arm;
  KoopmanMpc a(Weights(), arm.Model(), arm.dt, 1.0, "p"), b(a);
  const Vec2 q(0.2, 0.1), dq(0.0, 0.3);
  ControlInput with = At(0.2, q, dq, &parabola);
  ControlInput without = with;
  without.preview = nullptr;
  without.ddq_ref = Vec2(-1.4, 0.4);
  const Vec2 ua = a.Compute(with), ub = b.Compute(without);
  EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-9);
}

// The condensed Hessian changes with the weights only; SetGain re-forms it as if built so.
TEST(KoopmanMpcTest, SetGainEqualsBuildingWithTheGain) {
  const LinearArm arm;
  KoopmanMpc mpc(Weights(), arm.Model(), arm.dt, 1.0, "p");
  mpc.SetGain("r", 1, 0.5, "p");
  mpc.SetGain("q", -1, 300, "p");
  KoopmanMpcParams p = Weights();
  p.r[1] = 0.5;
  p.q = Vec2(300, 300);
  const KoopmanMpc built(p, arm.Model(), arm.dt, 1.0, "p");
  EXPECT_EQ(mpc.hessian(), built.hessian());
  EXPECT_THROW(mpc.SetGain("r", 0, -1, "p"), InputError);
  EXPECT_THROW(mpc.SetGain("horizon", -1, 3, "p"), InputError);
  EXPECT_EQ(mpc.hessian(), built.hessian()) << "a refused gain leaves the controller unchanged";
}

std::string BuildError(const std::string& block, double control_period = 0.01) {
  const LinearArm arm;
  ControllerContext context;
  context.plant = std::make_shared<model::TwoLinkArm>();
  context.control_period = control_period;
  context.t_final = 1;
  const std::string path = ::testing::TempDir() + "/koopctl_mpc_linear_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json";
  std::ofstream(path) << arm.Model()->ToJson().dump();
  Json j = Json::parse(block);
  j["type"] = "koopman_mpc";
  if (!j.contains("model")) j["model"] = path;
  ConfigNode node(j, "p.json", "controllers.mpc");
  try {
    MakeController(node, context);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(KoopmanMpcTest, BadInputNamesTheKey) {
  EXPECT_EQ(BuildError("{}"), "no error");
  EXPECT_EQ(BuildError(R"({"horizon": 0})"),
            "koopctl: p.json: controllers.mpc.horizon: expected an integer >= 1 and <= 1000, got 0");
  EXPECT_EQ(BuildError(R"({"period": 0.015})"),
            "koopctl: p.json: controllers.mpc.period: expected a whole multiple of the control period 0.01 s, got 0.015");
  EXPECT_EQ(BuildError(R"({"period": 0.015})", 0.005),
            "koopctl: p.json: controllers.mpc.period: expected a whole multiple of the model's sample time 0.01 s "
            "(the prediction step), got 0.015");
  EXPECT_EQ(BuildError(R"({"r": [0.1, -1]})"),
            "koopctl: p.json: controllers.mpc.r[1]: expected a finite number >= 0, got -1");
  EXPECT_EQ(BuildError(R"({"r": 0})"),
            "koopctl: p.json: controllers.mpc.r: r and r_delta are both 0 for joint 1; expected r > 0 or r_delta > 0 "
            "(the QP would be singular)");
  EXPECT_EQ(BuildError(R"({"input_bounds": {"lower": [-1, 2], "upper": 1}})"),
            "koopctl: p.json: controllers.mpc.input_bounds.lower[1]: expected a value <= upper (1), got 2");
  EXPECT_EQ(BuildError(R"({"output_bounds": {"lower": 1, "upper": 0}, "solver": "quickqp"})"),
            "koopctl: p.json: controllers.mpc.output_bounds.lower: expected a value <= upper (0), got 1");
  EXPECT_EQ(BuildError(R"({"output_bounds": {"lower": -1, "upper": 1}, "solver": "quickqp"})"),
            "koopctl: p.json: controllers.mpc.solver: quickqp takes box constraints only; output_bounds need bleic, "
            "dense_aul or dense_ipm");
  // A model of one joint for the two-joint arm.
  const std::string one_joint = ::testing::TempDir() + "/koopctl_mpc_one_joint.json";
  std::ofstream(one_joint) << koopman::KoopmanModel(koopman::Method::kEdmdc, 0.01, {"q1", "dq1"}, {"tau1"},
                                                    koopman::DictionaryList{{{koopman::IdentitySpec{}}}},
                                                    MatrixX::Identity(2, 2), MatrixX::Ones(2, 1), MatrixX::Identity(2, 2))
                                  .ToJson()
                                  .dump();
  EXPECT_EQ(BuildError(R"({"model": ")" + one_joint + R"("})"),
            "koopctl: p.json: controllers.mpc.model: the Koopman model has 2 states and 1 inputs; the plant's 2 joints "
            "need 4 states (q1..q2, dq1..dq2) and 2 inputs (tau1..tau2)");
  EXPECT_EQ(BuildError(R"({"q": [1, 2, 3]})"),
            "koopctl: p.json: controllers.mpc.q: expected 2 values (one per joint of two_link_arm), got 3");
}

// The paper's arm with the 50 N·m limit (problems/mpc_2dof.json, shortened to 2 s): the model is
// identified from data on the arm (the inline recipe), the run ends ok, the MPC's input bounds keep
// the command inside the limit (no saturation time at all) and it tracks the reference.
TEST(KoopmanMpcTest, PaperArmWithTheTorqueLimitNeverSaturates) {
  io::LoadOptions load;
  load.only = {"koopman_mpc"};
  load.build_model = [](ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration) {
    return std::make_shared<const koopman::KoopmanModel>(
        koopman::KoopmanModel::FromJson(app::RunModelRecipe(recipe, plant, integration), recipe.Location()));
  };
  io::Problem p = io::LoadProblem(std::string(KOOPCTL_SOURCE_DIR) + "/problems/mpc_2dof.json",
                                  {"simulation.t_final=2", "controllers.koopman_mpc.model.collect.episodes=10"}, load);
  ASSERT_EQ(p.plant->torque_limit().value(), Vec2(50, 50));
  auto& mpc = dynamic_cast<KoopmanMpc&>(*p.controllers.at(0).controller);
  report::MetricsAccumulator metrics;
  const sim::SimResult r = sim::Simulate(*p.plant, mpc, *p.reference, *p.disturbance, p.initial_state, p.simulation,
                                         {metrics.AsObserver()});
  const report::Metrics m = metrics.Result();
  EXPECT_EQ(r.status, sim::SimStatus::kOk) << r.message;
  EXPECT_EQ(m.saturation_time, Vec2::Zero());
  EXPECT_LE(m.max_abs_commanded_torque.maxCoeff(), 50.0);
  EXPECT_GT(m.max_abs_commanded_torque.maxCoeff(), 49.0) << "the transient should use the limit";
  EXPECT_EQ(mpc.stats().updates, 2001);
  EXPECT_EQ(mpc.stats().fallbacks, 0);
  // The run report's record: one solve time per update, wall and CPU, under `timing` only.
  const Json report = mpc.RunReport();
  EXPECT_EQ(report["updates"], 2001);
  EXPECT_EQ(report["solver"], "quickqp");
  EXPECT_EQ(mpc.stats().solve_seconds.size(), 2001u);
  EXPECT_EQ(mpc.stats().solve_cpu_seconds.size(), 2001u);
  EXPECT_GT(report["timing"]["solve"]["p99_s"].get<double>(), 0.0);
  EXPECT_GE(report["timing"]["solve"]["max_s"].get<double>(), report["timing"]["solve"]["p99_s"].get<double>());
  // From (pi/2, pi/4) onto sin t (q_d(0) = 0): after 2 s the error is below a tenth of the initial 1.57 rad.
  EXPECT_LT((r.q_final - Vec2::Constant(std::sin(r.t_end))).cwiseAbs().maxCoeff(), 0.157) << r.q_final.transpose();
}

}  // namespace
}  // namespace koopctl::control
