#include "lifted_pairs.hpp"

#include <cmath>
#include <limits>

#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {
namespace {

// A partial's matrices as numbers for SumOverChunksOnRanks, in a fixed order.
template <class M>
void Append(const M& m, std::vector<double>* out) {
  out->insert(out->end(), m.data(), m.data() + m.size());
}
template <class M>
void Take(const double** at, M* m) {
  std::copy(*at, *at + m->size(), m->data());
  *at += m->size();
}

}  // namespace

LiftedPairs::LiftedPairs(const ConcatenatedDictionary& lift, const ConcatenatedDictionary& input_lift,
                         const std::vector<MatrixX>& states, const std::vector<MatrixX>& inputs)
    : lift_(&lift), input_lift_(&input_lift), states_(&states), inputs_(&inputs) {
  n_ = lift.state_dim();
  delay_ = lift.delay();
  m_ = inputs.empty() ? 0 : static_cast<int>(inputs[0].cols());
  p_ = lift.size();
  q_ = m_ + input_lift.size();
  MakeChunks();
}

LiftedPairs::LiftedPairs(const Snapshots& s, const std::vector<MatrixX>& states, int delay)
    : states_(&states), snapshots_(&s) {
  n_ = states.empty() ? 0 : static_cast<int>(states[0].cols());
  delay_ = delay;
  p_ = s.p;
  q_ = s.q;
  MakeChunks();
  KOOPCTL_DEMAND(pairs_ == s.pairs);
}

void LiftedPairs::MakeChunks() {
  for (size_t e = 0; e < states_->size(); ++e) {
    const long usable = std::max(0L, (*states_)[e].rows() - delay_);
    if (usable == 0) continue;
    const long pairs = usable - 1;
    pairs_ += pairs;
    if (pairs == 0) {
      chunks_.push_back({static_cast<int>(e), 0, 0, true});
      continue;
    }
    for (long k = 0; k < pairs; k += kChunkPairs) {
      const long count = std::min(kChunkPairs, pairs - k);
      chunks_.push_back({static_cast<int>(e), k, count, k + count == pairs});
    }
  }
}

Eigen::Ref<const MatrixX> LiftedPairs::Columns(const PairChunk& c, MatrixX* buffer) const {
  if (snapshots_) return snapshots_->features[c.episode].middleCols(c.first, c.pairs + 1);
  const MatrixX& X = (*states_)[c.episode];
  buffer->resize(regressors(), c.pairs + 1);
  VectorX x_aug(n_ * (delay_ + 1)), u(m_);
  for (long j = 0; j <= c.pairs; ++j) {
    const long t = c.first + j + delay_;
    // x̃_t = [x_t, x_{t-1}, ..., x_{t-d}], all inside the episode.
    for (int lag = 0; lag <= delay_; ++lag) x_aug.segment(lag * n_, n_) = X.row(t - lag).transpose();
    if (m_ > 0) u = (*inputs_)[c.episode].row(t).transpose();
    double* col = buffer->col(j).data();
    lift_->DoLift(x_aug.data(), nullptr, col);
    for (int i = 0; i < m_; ++i) col[p_ + i] = u[i];
    if (input_lift_->size() > 0) input_lift_->DoLift(x_aug.data(), u.data(), col + p_ + m_);
  }
  KOOPCTL_THROW_UNLESS(buffer->allFinite(), "dictionary: non-finite lifted value in episode " << c.episode);
  return *buffer;
}

Eigen::Ref<const MatrixX> LiftedPairs::States(const PairChunk& c) const {
  return (*states_)[c.episode].middleRows(c.first + delay_, c.pairs + 1);
}

long LiftedPairs::WaveFor(int regressors, int p) {
  const double partial = 8.0 * regressors * (regressors + p + 1);
  return std::clamp(static_cast<long>(std::floor(64.0 * (1 << 20) / std::max(1.0, partial))), 2L, 32L);
}

NormalSums NormalEquations(const LiftedPairs& data, bool output_map) {
  const int r = data.regressors(), p = data.p(), n = data.state_dim();
  auto zero = [&] {
    NormalSums s;
    s.gram.setZero(r, r);
    s.cross.setZero(r, p);
    s.sum.setZero(r);
    s.zz_first.setZero(p, p), s.zz_last.setZero(p, p);
    if (output_map) s.zx.setZero(p, n);
    return s;
  };
  auto add = [&](const PairChunk& c, const Eigen::Ref<const MatrixX>& f, NormalSums* s) {
    const auto theta = f.leftCols(c.pairs);
    // rankUpdate computes one triangle, as BLAS dsyrk: half the flops of ΘᵀΘ.
    s->gram.selfadjointView<Eigen::Lower>().rankUpdate(theta);
    s->cross.noalias() += theta * f.block(0, 1, p, c.pairs).transpose();
    s->sum += theta.rowwise().sum();
    s->samples += c.pairs + (c.last ? 1 : 0);
    if (c.first == 0) s->zz_first.selfadjointView<Eigen::Lower>().rankUpdate(f.col(0).head(p));
    if (c.last) s->zz_last.selfadjointView<Eigen::Lower>().rankUpdate(f.col(c.pairs).head(p));
    if (!output_map) return;
    const long cols = c.pairs + (c.last ? 1 : 0);  // the next chunk starts at this one's last column
    s->zx.noalias() += f.topLeftCorner(p, cols) * data.States(c).topRows(cols);
  };
  auto combine = [&](NormalSums* a, const NormalSums& b) {
    a->gram += b.gram;
    a->cross += b.cross;
    a->sum += b.sum;
    a->samples += b.samples;
    a->zz_first += b.zz_first, a->zz_last += b.zz_last;
    if (output_map) a->zx += b.zx;
  };
  auto pack = [&](const NormalSums& t, std::vector<double>* v) {
    Append(t.gram, v), Append(t.cross, v), Append(t.sum, v), Append(t.zz_first, v), Append(t.zz_last, v);
    Append(t.zx, v);
    v->push_back(static_cast<double>(t.samples));  // exact: far below 2^53
  };
  auto unpack = [&](const double* at) {
    NormalSums t = zero();
    Take(&at, &t.gram), Take(&at, &t.cross), Take(&at, &t.sum), Take(&at, &t.zz_first), Take(&at, &t.zz_last);
    Take(&at, &t.zx);
    t.samples = static_cast<long>(*at);
    return t;
  };
  NormalSums out = SumOverChunksOnRanks<NormalSums>(data, zero, add, combine, pack, unpack);
  out.gram = out.gram.selfadjointView<Eigen::Lower>();
  out.zz_first = out.zz_first.selfadjointView<Eigen::Lower>();
  out.zz_last = out.zz_last.selfadjointView<Eigen::Lower>();
  return out;
}

void Residuals(const LiftedPairs& data, const MatrixX& W, const MatrixX& C, double* sse, VectorX* sse_state) {
  struct Sse {
    double total = 0;
    VectorX state;
  };
  const int p = data.p();
  const MatrixX Wt = W.transpose();
  auto zero = [&] { return Sse{0, VectorX::Zero(C.rows())}; };
  // Computed directly: the normal-equation shortcut |Y|² - 2 tr(WᵀH) + tr(WᵀGW) loses everything
  // to cancellation when the fit is exact.
  auto add = [&](const PairChunk& c, const Eigen::Ref<const MatrixX>& f, Sse* s) {
    if (c.pairs == 0) return;
    const MatrixX r = f.block(0, 1, p, c.pairs) - Wt * f.leftCols(c.pairs);
    s->total += r.squaredNorm();
    s->state += (C * r).rowwise().squaredNorm();
  };
  auto combine = [](Sse* a, const Sse& b) { a->total += b.total, a->state += b.state; };
  auto pack = [](const Sse& t, std::vector<double>* v) { v->push_back(t.total), Append(t.state, v); };
  auto unpack = [&](const double* at) {
    Sse t = zero();
    t.total = *at++;
    Take(&at, &t.state);
    return t;
  };
  const Sse s = SumOverChunksOnRanks<Sse>(data, zero, add, combine, pack, unpack);
  *sse = s.total;
  *sse_state = s.state;
}

bool ResidualsFromSums(const NormalSums& sums, const MatrixX& W, const MatrixX& C, long chunks, double* sse,
                       VectorX* sse_state, double* bound) {
  const long p = W.cols(), r = W.rows();
  const MatrixX yy = sums.gram.topLeftCorner(p, p) - sums.zz_first + sums.zz_last;
  const MatrixX hw = sums.cross.transpose() * W;
  MatrixX e = yy - hw - hw.transpose();
  e.noalias() += W.transpose() * (sums.gram * W);
  const VectorX root_g = sums.gram.diagonal().cwiseMax(0.0).cwiseSqrt();
  const VectorX v = yy.diagonal().cwiseMax(0.0).cwiseSqrt() + W.cwiseAbs().transpose() * root_g;
  const double gamma = std::numeric_limits<double>::epsilon() *
                       (std::sqrt(static_cast<double>(kChunkPairs)) + std::log2(std::max(1.0, static_cast<double>(chunks))) +
                        std::sqrt(static_cast<double>(r)) + 4.0);
  const double total = e.trace(), total_bound = gamma * v.squaredNorm();
  const VectorX state = (C * e * C.transpose()).diagonal();
  const VectorX state_bound = gamma * (C.cwiseAbs() * v).array().square().matrix();
  // A sum within its bound of zero is no answer (an exact fit's residual is pure rounding).
  double worst = total > 0 ? total_bound / total : INFINITY;
  for (long i = 0; i < state.size(); ++i)
    worst = std::max(worst, state[i] > 0 ? state_bound[i] / state[i] : state_bound[i] > 0 ? INFINITY : 0.0);
  *bound = worst;
  if (!(worst <= kResidualShortcutError)) return false;
  *sse = total;
  *sse_state = state;
  return true;
}

}  // namespace koopctl::koopman::internal
