#include "koopctl/control/controllers/koopman_mpc.hpp"

#include <optimization.h>  // ALGLIB minqp (private to the library)

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <time.h>  // clock_gettime(CLOCK_THREAD_CPUTIME_ID)

#include "koopctl/core/error.hpp"
#include "koopctl/core/joint_names.hpp"
#include "model_joints.hpp"

namespace koopctl::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// k when `ratio` is within 1e-9 (relative) of a whole number k >= 1, else 0.
long WholeMultiple(double ratio) {
  const long k = std::lround(ratio);
  return k >= 1 && std::abs(ratio - static_cast<double>(k)) <= 1e-9 * ratio ? k : 0;
}

void ToAlglib(const VectorX& v, alglib::real_1d_array* out) {
  if (out->length() != v.size()) out->setlength(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) (*out)[i] = v[i];
}

alglib::real_2d_array ToAlglib(const MatrixX& m) {
  alglib::real_2d_array out;
  out.setlength(m.rows(), m.cols());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out[r][c] = m(r, c);
  return out;
}

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  const size_t k = std::min(v.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace

void MpcBounds::Validate(const std::string& where) const {
  // Before the plant sizes them, either side may be one value for every joint.
  const Eigen::Index n = std::max(lower.size(), upper.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = lower[lower.size() == 1 ? 0 : std::min(i, lower.size() - 1)];
    const double hi = upper[upper.size() == 1 ? 0 : std::min(i, upper.size() - 1)];
    KOOPCTL_THROW_UNLESS(lo <= hi, where << ".lower" << (lower.size() == 1 ? "" : "[" + std::to_string(i) + "]")
                                         << ": expected a value <= upper (" << hi << "), got " << lo);
  }
}

void KoopmanMpcParams::Validate(const std::string& where) const {
  const Eigen::Index n = std::max(r.size(), r_delta.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ri = r[r.size() == 1 ? 0 : std::min(i, r.size() - 1)];
    const double di = r_delta[r_delta.size() == 1 ? 0 : std::min(i, r_delta.size() - 1)];
    KOOPCTL_THROW_UNLESS(ri > 0 || di > 0, where << ".r" << (r.size() == 1 ? "" : "[" + std::to_string(i) + "]")
                                                 << ": r and r_delta are both 0 for joint " << i + 1
                                                 << "; expected r > 0 or r_delta > 0 (the QP would be singular)");
  }
  if (input_bounds) input_bounds->Validate(where + ".input_bounds");
  if (output_bounds) output_bounds->Validate(where + ".output_bounds");
}

// Everything that depends on the model and the weights (formed by Condense), the per-update
// vectors, and the solver state.
struct KoopmanMpc::Qp {
  int m = 0, p = 0, N = 0, ny = 0, nv = 0, nc = 0;  // inputs, lift, horizon, tracked outputs, variables, constraints
  MatrixX Ap, Bp;         // the model over one MPC period, input columns in joint order
  MatrixX Cy;             // tracked outputs: q1..qN, then dq1..dqN when velocities are weighted
  VectorX qbar;           // diag of Q̄ over the horizon (N ny)
  MatrixX H;              // condensed Hessian, nv x nv
  Eigen::LLT<MatrixX> llt;  // its Cholesky factor: the unconstrained optimum -H⁻¹ g, per update
  MatrixX Gz, Gr;         // g = Gz z0 - Gr ref - [R_Δ u_prev; 0]
  MatrixX Phi_q, Gamma_q; // joint angles over the horizon = Phi_q z0 + Gamma_q U (output bounds)
  VectorX ylo, yhi;       // output bounds over the horizon
  VectorX lo, hi;         // input bounds over the horizon
  MpcSolver solver = MpcSolver::kQuickQp;
  // Per update.
  VectorX x, z0, ref, g, U, warm, cl, cu, y, yu;  // y: a candidate solution; yu: the unconstrained optimum
  // A guessed active set's equality-constrained optimum (TryActiveSet), preallocated.
  std::vector<signed char> side;  // -1 at the lower bound, +1 at the upper, 0 free
  std::vector<int> free_index;
  MatrixX Hff;
  VectorX rhs, grad;
  alglib::minqpstate state;
  alglib::minqpreport report;
  alglib::real_1d_array a_b, a_x, a_cl, a_cu;
  alglib::real_2d_array a_gamma;
};

// The QP is convex, so a point that meets the KKT conditions is its solution, exactly. For a guessed
// active set (`side`: each variable at its lower bound, its upper bound, or free) the only candidate
// is the optimum with those variables held at their bounds: H_FF U_F = -(g_F + H_FA U_A). It is the
// solution when U_F lies within its bounds, the gradient H U + g points out of the box at every
// held variable (>= 0 at a lower bound, <= 0 at an upper), and the output bounds (if any) hold
// (their multipliers are then zero). Writes it to `y` and returns true then; false otherwise, when
// the guess is wrong (the solver then runs). Allocates nothing.
bool KoopmanMpc::TryActiveSet() {
  Qp& qp = *qp_;
  qp.free_index.clear();
  for (int i = 0; i < qp.nv; ++i) {
    if (qp.side[static_cast<size_t>(i)] == 0) {
      qp.free_index.push_back(i);
    } else {
      qp.y[i] = qp.side[static_cast<size_t>(i)] < 0 ? qp.lo[i] : qp.hi[i];
      if (!std::isfinite(qp.y[i])) return false;
    }
  }
  const int nf = static_cast<int>(qp.free_index.size());
  if (nf > 0) {
    for (int a = 0; a < nf; ++a) {
      const int i = qp.free_index[static_cast<size_t>(a)];
      double r = -qp.g[i];
      for (int k = 0; k < qp.nv; ++k) {
        if (qp.side[static_cast<size_t>(k)] != 0) r -= qp.H(i, k) * qp.y[k];
      }
      qp.rhs[a] = r;
      for (int b = 0; b < nf; ++b) qp.Hff(a, b) = qp.H(i, qp.free_index[static_cast<size_t>(b)]);
    }
    // In place: H_FF is a principal block of a positive definite H, so positive definite too.
    Eigen::Ref<MatrixX> block = qp.Hff.topLeftCorner(nf, nf);
    Eigen::LLT<Eigen::Ref<MatrixX>> llt(block);
    if (llt.info() != Eigen::Success) return false;
    auto rhs = qp.rhs.head(nf);
    llt.solveInPlace(rhs);
    for (int a = 0; a < nf; ++a) {
      const int i = qp.free_index[static_cast<size_t>(a)];
      if (!(qp.rhs[a] >= qp.lo[i] && qp.rhs[a] <= qp.hi[i])) return false;
      qp.y[i] = qp.rhs[a];
    }
  }
  qp.grad.noalias() = qp.H * qp.y;
  qp.grad += qp.g;
  for (int i = 0; i < qp.nv; ++i) {
    const signed char s = qp.side[static_cast<size_t>(i)];
    if ((s < 0 && !(qp.grad[i] >= 0)) || (s > 0 && !(qp.grad[i] <= 0))) return false;
  }
  return OutputsWithinBounds(qp.y);
}

bool KoopmanMpc::OutputsWithinBounds(const VectorX& U) {
  Qp& qp = *qp_;
  if (qp.nc == 0) return true;
  qp.cl.noalias() = qp.Phi_q * qp.z0;
  qp.cl.noalias() += qp.Gamma_q * U;
  return (qp.cl.array() >= qp.ylo.array()).all() && (qp.cl.array() <= qp.yhi.array()).all();
}

KoopmanMpc::KoopmanMpc(const KoopmanMpcParams& params, std::shared_ptr<const koopman::KoopmanModel> model,
                       double control_period, double t_final, const std::string& where)
    : params_(params),
      model_(std::move(model)),
      where_(where),
      joints_(static_cast<int>(params.q.size())),
      qp_(std::make_unique<Qp>()) {
  KOOPCTL_DEMAND(model_ != nullptr && control_period > 0);
  params_.Validate(where_);
  const koopman::KoopmanModel& k = *model_;
  KOOPCTL_THROW_UNLESS(k.state_dim() == 2 * joints_ && k.input_dim() == joints_,
                       where_ << ".model: the Koopman model has " << k.state_dim() << " states and " << k.input_dim()
                              << " inputs; the plant's " << joints_ << " joints need " << 2 * joints_
                              << " states (q1..q" << joints_ << ", dq1..dq" << joints_ << ") and " << joints_
                              << " inputs (tau1..tau" << joints_ << ")");
  const std::string model_key = where_ + ".model";
  for (const auto& name : JointStateNames(joints_)) {
    state_index_.push_back(internal::ModelIndexOf(k.state_names(), name, model_key, "state", "koopman_mpc", joints_));
  }
  for (const auto& name : JointInputNames(joints_)) {
    input_index_.push_back(internal::ModelIndexOf(k.input_names(), name, model_key, "input", "koopman_mpc", joints_));
  }
  KOOPCTL_THROW_UNLESS(k.feature_dim() == k.input_dim(),
                       where_ << ".model: the Koopman model has input_product terms (" << k.feature_dim()
                              << " input features for " << k.input_dim()
                              << " inputs); koopman_mpc needs a model linear in the inputs, z+ = A z + B u");
  KOOPCTL_THROW_UNLESS(k.delay() == 0, where_ << ".model: a delay dictionary (" << k.delay()
                                              << " lags) is not supported by koopman_mpc; expected a model without delay");
  period_ = params_.period.value_or(k.dt());
  stride_ = WholeMultiple(period_ / control_period);
  KOOPCTL_THROW_UNLESS(stride_ > 0, where_ << ".period: expected a whole multiple of the control period "
                                           << control_period << " s, got " << period_);
  const long steps = WholeMultiple(period_ / k.dt());
  KOOPCTL_THROW_UNLESS(steps > 0, where_ << ".period: expected a whole multiple of the model's sample time "
                                         << k.dt() << " s (the prediction step), got " << period_);
  for (const auto* b : {&params_.input_bounds, &params_.output_bounds}) {
    if (*b) KOOPCTL_DEMAND((*b)->lower.size() == joints_ && (*b)->upper.size() == joints_);
  }

  Qp& qp = *qp_;
  qp.m = joints_;
  qp.p = k.lifted_dim();
  qp.N = static_cast<int>(params_.horizon);
  qp.nv = qp.N * qp.m;
  // The input held over `steps` model samples: A_p = A^steps, B_p = Σ_{i<steps} A^i B.
  MatrixX B(qp.p, qp.m);
  for (int i = 0; i < qp.m; ++i) B.col(i) = k.B().col(input_index_[static_cast<size_t>(i)]);
  qp.Ap = MatrixX::Identity(qp.p, qp.p);
  qp.Bp = MatrixX::Zero(qp.p, qp.m);
  for (long s = 0; s < steps; ++s) {
    qp.Bp += qp.Ap * B;
    qp.Ap = k.A() * qp.Ap;
  }
  qp.lo = VectorX::Constant(qp.nv, -kInf);
  qp.hi = VectorX::Constant(qp.nv, kInf);
  if (params_.input_bounds) {
    for (int j = 0; j < qp.N; ++j) {
      qp.lo.segment(j * qp.m, qp.m) = params_.input_bounds->lower;
      qp.hi.segment(j * qp.m, qp.m) = params_.input_bounds->upper;
    }
  }
  qp.solver = params_.solver != MpcSolver::kAuto ? params_.solver
              : params_.output_bounds           ? MpcSolver::kDenseIpm
                                                : MpcSolver::kQuickQp;
  KOOPCTL_THROW_UNLESS(!(params_.output_bounds && qp.solver == MpcSolver::kQuickQp),
                       where_ << ".solver: quickqp takes box constraints only; output_bounds need bleic, dense_aul or dense_ipm");
  // The joint-angle rows of the prediction, for the output bounds.
  if (params_.output_bounds) {
    qp.nc = qp.N * qp.m;
    MatrixX Cq(qp.m, qp.p);
    for (int i = 0; i < qp.m; ++i) Cq.row(i) = k.C().row(state_index_[static_cast<size_t>(i)]);
    qp.Phi_q = MatrixX::Zero(qp.nc, qp.p);
    qp.Gamma_q = MatrixX::Zero(qp.nc, qp.nv);
    MatrixX power = qp.Ap;  // A_p^j
    MatrixX CApB = Cq * qp.Bp;  // C A_p^{j-1-i} B_p, by lag
    std::vector<MatrixX> lag{CApB};
    MatrixX Apl = MatrixX::Identity(qp.p, qp.p);
    for (int j = 1; j < qp.N; ++j) {
      Apl = qp.Ap * Apl;
      lag.push_back(Cq * Apl * qp.Bp);
    }
    for (int j = 0; j < qp.N; ++j) {
      qp.Phi_q.middleRows(j * qp.m, qp.m) = Cq * power;
      power = qp.Ap * power;
      for (int i = 0; i <= j; ++i) qp.Gamma_q.block(j * qp.m, i * qp.m, qp.m, qp.m) = lag[static_cast<size_t>(j - i)];
    }
    qp.ylo.resize(qp.nc);
    qp.yhi.resize(qp.nc);
    for (int j = 0; j < qp.N; ++j) {
      qp.ylo.segment(j * qp.m, qp.m) = params_.output_bounds->lower;
      qp.yhi.segment(j * qp.m, qp.m) = params_.output_bounds->upper;
    }
    qp.a_gamma = ToAlglib(qp.Gamma_q);
  }
  qp.x.resize(k.state_dim());
  qp.U = qp.warm = qp.y = qp.yu = qp.rhs = qp.grad = VectorX::Zero(qp.nv);
  qp.side.assign(static_cast<size_t>(qp.nv), 0);
  qp.free_index.reserve(static_cast<size_t>(qp.nv));
  qp.Hff.resize(qp.nv, qp.nv);
  Condense();
  stats_.solve_seconds.reserve(static_cast<size_t>(std::ceil(t_final / period_)) + 2);
  stats_.solve_cpu_seconds.reserve(stats_.solve_seconds.capacity());
  Reset();
}

KoopmanMpc::KoopmanMpc(const KoopmanMpc& other)
    : Controller(other),
      params_(other.params_),
      model_(other.model_),
      where_(other.where_),
      joints_(other.joints_),
      period_(other.period_),
      stride_(other.stride_),
      state_index_(other.state_index_),
      input_index_(other.input_index_),
      qp_(std::make_unique<Qp>(*other.qp_)),
      sample_(other.sample_),
      u_applied_(other.u_applied_),
      stats_(other.stats_) {
  // A copied vector keeps only its size: the record needs the capacity reserved for a whole run.
  stats_.solve_seconds.reserve(other.stats_.solve_seconds.capacity());
  stats_.solve_cpu_seconds.reserve(other.stats_.solve_cpu_seconds.capacity());
}

KoopmanMpc::~KoopmanMpc() = default;

const MatrixX& KoopmanMpc::hessian() const { return qp_->H; }
const VectorX& KoopmanMpc::plan() const { return qp_->U; }

void KoopmanMpc::Condense() {
  Qp& qp = *qp_;
  const koopman::KoopmanModel& k = *model_;
  const int m = qp.m, p = qp.p, N = qp.N;
  const bool velocity = (params_.q_velocity.array() > 0).any();
  qp.ny = velocity ? 2 * m : m;
  const int ny = qp.ny;
  qp.Cy.resize(ny, p);
  VectorX qdiag(ny);
  for (int i = 0; i < ny; ++i) {
    qp.Cy.row(i) = k.C().row(state_index_[static_cast<size_t>(i)]);
    qdiag[i] = i < m ? params_.q[i] : params_.q_velocity[i - m];
  }
  qp.qbar = qdiag.replicate(N, 1);
  // Φ (block j: C_y A_p^{j+1}) and Γ (block (j, i): C_y A_p^{j-i} B_p for i <= j).
  MatrixX Phi(N * ny, p), Gamma = MatrixX::Zero(N * ny, qp.nv);
  std::vector<MatrixX> lag;
  MatrixX power = MatrixX::Identity(p, p);
  for (int j = 0; j < N; ++j) {
    lag.push_back(qp.Cy * power * qp.Bp);
    power = qp.Ap * power;
    Phi.middleRows(j * ny, ny) = qp.Cy * power;
  }
  for (int j = 0; j < N; ++j)
    for (int i = 0; i <= j; ++i) Gamma.block(j * ny, i * m, ny, m) = lag[static_cast<size_t>(j - i)];
  const MatrixX QGamma = qp.qbar.asDiagonal() * Gamma;
  qp.Gr = QGamma.transpose();
  qp.Gz = qp.Gr * Phi;
  qp.H = Gamma.transpose() * QGamma;
  // R on every input; R_Δ on u_0 - u_{-1} (u_{-1} in g) and on u_j - u_{j-1}: D^T R̄_Δ D is block tridiagonal.
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < m; ++i) {
      const int a = j * m + i;
      qp.H(a, a) += params_.r[i] + params_.r_delta[i] * (j + 1 < N ? 2 : 1);
      if (j + 1 < N) {
        qp.H(a, a + m) -= params_.r_delta[i];
        qp.H(a + m, a) -= params_.r_delta[i];
      }
    }
  }
  qp.H = 0.5 * (qp.H + qp.H.transpose());
  qp.llt.compute(qp.H);
  KOOPCTL_THROW_UNLESS(qp.llt.info() == Eigen::Success,
                       where_ << ": the weights make the condensed QP singular; expected r > 0 or r_delta > 0 on every joint");

  // The solver: the Hessian is set here, once; each update sets the linear term, the starting
  // point and (with output bounds) the constraint bounds.
  alglib::minqpcreate(qp.nv, qp.state);
  alglib::minqpsetquadraticterm(qp.state, ToAlglib(qp.H), true);
  alglib::real_1d_array lo, hi;
  ToAlglib(qp.lo, &lo);
  ToAlglib(qp.hi, &hi);
  alglib::minqpsetbc(qp.state, lo, hi);
  alglib::minqpsetscaleautodiag(qp.state);
  const auto its = static_cast<alglib::ae_int_t>(params_.max_iterations);
  switch (qp.solver) {
    case MpcSolver::kQuickQp:
      alglib::minqpsetalgoquickqp(qp.state, 0.0, 0.0, 1e-12, its, true);
      break;
    case MpcSolver::kBleic:
      alglib::minqpsetalgobleic(qp.state, 0.0, 0.0, 1e-12, its);
      break;
    case MpcSolver::kDenseAul:
      // Outer (multiplier) iterations: 0 lets ALGLIB choose (10); the limit bounds its inner ones.
      alglib::minqpsetalgodenseaul(qp.state, 1e-12, 1e4, 0);
      break;
    case MpcSolver::kDenseIpm:
    case MpcSolver::kAuto:
      alglib::minqpsetalgodenseipm(qp.state, 1e-10);
      break;
  }
}

void KoopmanMpc::Reset() {
  sample_ = 0;
  u_applied_ = JointVec::Zero(joints_);
  qp_->U.setZero();
  // The records keep their capacity: no allocation per update.
  std::vector<double> wall = std::move(stats_.solve_seconds), cpu = std::move(stats_.solve_cpu_seconds);
  wall.clear();
  cpu.clear();
  stats_ = MpcStats{};
  stats_.solve_seconds = std::move(wall);
  stats_.solve_cpu_seconds = std::move(cpu);
}

JointVec KoopmanMpc::Compute(const ControlInput& in) {
  if (sample_++ % stride_ == 0) {
    Solve(in);
    u_applied_ = qp_->U.head(joints_);
  }
  return u_applied_;
}

void KoopmanMpc::Solve(const ControlInput& in) {
  // The whole update is timed: the lift and the linear term are part of what the period must hold.
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuSeconds();
  SetLinearTerm(in);
  long its = 0;
  int code = 1;
  if (SettleByKkt()) qp_->U = qp_->y;
  else SolveWithMinqp(&its, &code);
  Qp& qp = *qp_;
  const bool ok = code > 0 && code != 5 && qp.U.allFinite();  // 5: the iteration limit
  if (!ok) {
    ++stats_.fallbacks;
    ++(code == 5 ? stats_.iteration_limit : stats_.solver_failures);
    qp.U = qp.warm;  // within the input bounds: the previous plan was
  }
  const double cpu_seconds = ThreadCpuSeconds() - cpu_start;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  ++stats_.updates;
  stats_.iterations_total += its;
  stats_.iterations_max = std::max(stats_.iterations_max, its);
  if (stats_.solve_seconds.size() < stats_.solve_seconds.capacity()) stats_.solve_seconds.push_back(seconds);
  if (stats_.solve_cpu_seconds.size() < stats_.solve_cpu_seconds.capacity()) stats_.solve_cpu_seconds.push_back(cpu_seconds);
}

void KoopmanMpc::SetLinearTerm(const ControlInput& in) {
  Qp& qp = *qp_;
  const int m = qp.m, N = qp.N, ny = qp.ny;
  for (int i = 0; i < m; ++i) {
    qp.x[state_index_[static_cast<size_t>(i)]] = in.q[i];
    qp.x[state_index_[static_cast<size_t>(m + i)]] = in.dq[i];
  }
  qp.z0 = model_->Lift(qp.x);
  // The reference at t + j T_p, j = 1..N: previewed, or extrapolated from its derivatives.
  qp.ref.resize(N * ny);
  JointVec rq(m), rdq(m);  // fixed capacity: on the stack
  for (int j = 0; j < N; ++j) {
    const double tau = (j + 1) * period_;
    if (in.preview) {
      in.preview->Preview(in.t + tau, &rq, &rdq);
    } else {
      rq = in.q_ref + tau * in.dq_ref + 0.5 * tau * tau * in.ddq_ref;
      rdq = in.dq_ref + tau * in.ddq_ref;
    }
    qp.ref.segment(j * ny, m) = rq;
    if (ny > m) qp.ref.segment(j * ny + m, m) = rdq;
  }
  qp.g.noalias() = qp.Gz * qp.z0;
  qp.g.noalias() -= qp.Gr * qp.ref;
  qp.g.head(m) -= params_.r_delta.cwiseProduct(u_applied_);
  // Warm start: the previous plan shifted by one period, its last move repeated.
  qp.warm.head(qp.nv - m) = qp.U.tail(qp.nv - m);
  qp.warm.tail(m) = qp.U.tail(m);
}

bool KoopmanMpc::SettleByKkt() {
  Qp& qp = *qp_;
  // The QP is convex: when its unconstrained optimum -H⁻¹ g meets every bound, it is the solution
  // (the KKT conditions hold with all multipliers zero), exactly, and no solver needs to run.
  qp.yu = qp.g;
  qp.llt.solveInPlace(qp.yu);
  qp.yu = -qp.yu;
  const bool inside = (qp.yu.array() >= qp.lo.array()).all() && (qp.yu.array() <= qp.hi.array()).all();
  if (inside && OutputsWithinBounds(qp.yu)) {
    qp.y = qp.yu;
    ++stats_.unconstrained;
    return true;
  }
  // Else two guesses of the active set, each checked by the KKT conditions (TryActiveSet): the
  // bounds the shifted previous plan holds (the constraints persist between updates), then those
  // the unconstrained optimum violates.
  bool held = false;
  for (int i = 0; i < qp.nv; ++i) {
    // minqp may return a held move a rounding error inside its bound (its scaled stopping test).
    const double eps = 1e-9 * (1 + std::abs(qp.warm[i]));
    qp.side[static_cast<size_t>(i)] = qp.warm[i] - qp.lo[i] <= eps ? -1 : qp.hi[i] - qp.warm[i] <= eps ? 1 : 0;
    held = held || qp.side[static_cast<size_t>(i)] != 0;
  }
  bool settled = held && TryActiveSet();  // none held: the unconstrained optimum, already refused
  if (!settled && !inside) {
    for (int i = 0; i < qp.nv; ++i) {
      qp.side[static_cast<size_t>(i)] = qp.yu[i] < qp.lo[i] ? -1 : qp.yu[i] > qp.hi[i] ? 1 : 0;
    }
    settled = TryActiveSet();
  }
  if (settled) ++stats_.active_set;
  return settled;
}

void KoopmanMpc::SolveWithMinqp(long* its, int* code) {
  Qp& qp = *qp_;
  ToAlglib(qp.g, &qp.a_b);
  ToAlglib(qp.warm, &qp.a_x);
  alglib::minqpsetlinearterm(qp.state, qp.a_b);
  alglib::minqpsetstartingpoint(qp.state, qp.a_x);
  if (qp.nc > 0) {
    qp.cl.noalias() = qp.Phi_q * qp.z0;
    qp.cu = qp.yhi - qp.cl;
    qp.cl = qp.ylo - qp.cl;
    ToAlglib(qp.cl, &qp.a_cl);
    ToAlglib(qp.cu, &qp.a_cu);
    alglib::minqpsetlc2dense(qp.state, qp.a_gamma, qp.a_cl, qp.a_cu, qp.nc);
  }
  alglib::minqpoptimize(qp.state);
  alglib::minqpresultsbuf(qp.state, qp.a_x, qp.report);
  *its = static_cast<long>(qp.report.inneriterationscount + qp.report.outeriterationscount);
  *code = static_cast<int>(qp.report.terminationtype);
  if (*code > 0 && *code != 5) {  // 5: the iteration limit
    for (int i = 0; i < qp.nv; ++i) qp.U[i] = qp.a_x[i];
  }
}

void KoopmanMpc::SetGain(const std::string& name, int joint, double value, const std::string& where) {
  KoopmanMpcParams p = params_;
  JointVec* gain = name == "q"            ? &p.q
                   : name == "q_velocity" ? &p.q_velocity
                   : name == "r"          ? &p.r
                   : name == "r_delta"    ? &p.r_delta
                                          : nullptr;
  if (!gain) Controller::SetGain(name, joint, value, where);  // throws, naming the gains
  KOOPCTL_THROW_UNLESS(std::isfinite(value) && value >= 0,
                       where << "." << name << ": expected a finite value >= 0, got " << value);
  SetJointGain(*gain, joint, value, where + "." + name);
  p.Validate(where);
  const KoopmanMpcParams old = params_;
  params_ = p;
  try {
    Condense();
  } catch (...) {
    params_ = old;
    Condense();
    throw;
  }
}

std::string KoopmanMpc::Note() const {
  if (stats_.fallbacks == 0) return {};
  std::ostringstream note;
  note << stats_.fallbacks << " of " << stats_.updates
       << " MPC updates fell back to the previous plan shifted by one period (" << stats_.iteration_limit
       << " at the iteration limit, " << stats_.solver_failures << " solver failures)";
  return note.str();
}

Json KoopmanMpc::RunReport() const {
  const Qp& qp = *qp_;
  Json j;
  j["solver"] = schema::ToName(qp.solver);
  j["horizon"] = params_.horizon;
  j["period"] = period_;
  j["variables"] = qp.nv;
  j["lifted_dim"] = qp.p;
  j["output_constraints"] = qp.nc;
  j["updates"] = stats_.updates;
  j["unconstrained"] = stats_.unconstrained;
  j["active_set"] = stats_.active_set;
  j["fallbacks"] = stats_.fallbacks;
  j["iteration_limit"] = stats_.iteration_limit;
  j["solver_failures"] = stats_.solver_failures;
  j["iterations"] = {{"total", stats_.iterations_total},
                     {"max", stats_.iterations_max},
                     {"mean", stats_.updates ? static_cast<double>(stats_.iterations_total) / static_cast<double>(stats_.updates) : 0.0}};
  const auto summary = [&](const std::vector<double>& s) {
    const double p99 = Quantile(s, 0.99);
    return Json{{"median_s", Quantile(s, 0.5)},
                {"p99_s", p99},
                {"max_s", s.empty() ? 0.0 : *std::max_element(s.begin(), s.end())},
                {"p99_over_period", p99 / period_}};
  };
  // Wall times (steady clock), and the thread's CPU time, which a shared core does not inflate.
  j["timing"] = {{"solve", summary(stats_.solve_seconds)}, {"solve_cpu", summary(stats_.solve_cpu_seconds)}};
  return j;
}

}  // namespace koopctl::control
