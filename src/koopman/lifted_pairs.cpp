#include "lifted_pairs.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {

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
    if (output_map) s.zz_last.setZero(p, p), s.zx.setZero(p, n);
    return s;
  };
  auto add = [&](const PairChunk& c, const Eigen::Ref<const MatrixX>& f, NormalSums* s) {
    const auto theta = f.leftCols(c.pairs);
    // rankUpdate computes one triangle, as BLAS dsyrk: half the flops of ΘᵀΘ.
    s->gram.selfadjointView<Eigen::Lower>().rankUpdate(theta);
    s->cross.noalias() += theta * f.block(0, 1, p, c.pairs).transpose();
    s->sum += theta.rowwise().sum();
    s->samples += c.pairs + (c.last ? 1 : 0);
    if (!output_map) return;
    const long cols = c.pairs + (c.last ? 1 : 0);  // the next chunk starts at this one's last column
    s->zx.noalias() += f.topLeftCorner(p, cols) * data.States(c).topRows(cols);
    if (c.last) s->zz_last.selfadjointView<Eigen::Lower>().rankUpdate(f.col(c.pairs).head(p));
  };
  auto combine = [&](NormalSums* a, const NormalSums& b) {
    a->gram += b.gram;
    a->cross += b.cross;
    a->sum += b.sum;
    a->samples += b.samples;
    if (output_map) a->zz_last += b.zz_last, a->zx += b.zx;
  };
  NormalSums out = SumOverChunks<NormalSums>(data, zero, add, combine);
  out.gram = out.gram.selfadjointView<Eigen::Lower>();
  if (output_map) out.zz_last = out.zz_last.selfadjointView<Eigen::Lower>();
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
  const Sse s = SumOverChunks<Sse>(data, zero, add, combine);
  *sse = s.total;
  *sse_state = s.state;
}

}  // namespace koopctl::koopman::internal
