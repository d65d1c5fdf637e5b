#pragma once
// Internal: the snapshot pairs of identification in fixed-size chunks, lifted on the fly from the
// raw states and inputs (streaming: memory O(chunk x regressors) per thread) or read from lifted
// features held in memory (the solves that need all of Θ), and sums over the chunks whose bits do
// not depend on the thread count.
//
// A chunk is `pairs` consecutive snapshot pairs of one episode: pairs first .. first + pairs - 1,
// whose regressors are the lifted usable samples first .. first + pairs - 1 (usable sample k is
// sample k + delay) and whose targets are rows 0..p-1 of samples first + 1 .. first + pairs. Its
// columns are those pairs + 1 lifted samples, so pairs never cross an episode.
//
// SumOverChunks fixes the summation order by the data alone: chunks of kChunkPairs, each summing
// into its own partial, the partials added in a fixed pairwise tree over chunk indices (the chunk
// tree), computed a wave of chunks at a time (the wave's size depends only on the problem's
// dimensions, and only bounds memory). Split across MPI ranks, each rank sums whole nodes of the
// same tree and rank 0 adds them as the tree says (SumOverChunksOnRanks): the same bits for any
// thread and rank count.

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <exception>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "fit.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"

namespace koopctl::koopman::internal {

/// Pairs per chunk: fixed (never derived from the thread count). 1024 columns of the recommended
/// lift's 153 regressors are 1.2 MiB, about one core's L2 cache.
constexpr long kChunkPairs = 1024;

struct PairChunk {
  int episode = 0;
  long first = 0;      ///< first pair (= its usable sample index)
  long pairs = 0;      ///< 0 only for an episode with one usable sample (it still lifts one column)
  bool last = false;   ///< its last column is the episode's last usable sample
};

class LiftedPairs {
 public:
  /// Streaming: each chunk is lifted when it is read.
  LiftedPairs(const ConcatenatedDictionary& lift, const ConcatenatedDictionary& input_lift,
              const std::vector<MatrixX>& states, const std::vector<MatrixX>& inputs);
  /// In memory: chunks are column blocks of the lifted features.
  LiftedPairs(const Snapshots& s, const std::vector<MatrixX>& states, int delay);

  int p() const { return p_; }
  int q() const { return q_; }
  int regressors() const { return p_ + q_; }
  int state_dim() const { return n_; }
  long pairs() const { return pairs_; }
  bool streaming() const { return snapshots_ == nullptr; }
  /// Sums over the chunks split across the MPI ranks (SumOverChunksOnRanks): every rank holds the
  /// same data and calls the same sums.
  bool distributed() const { return distributed_; }
  void set_distributed(bool on) { distributed_ = on; }
  const std::vector<PairChunk>& chunks() const { return chunks_; }

  /// The chunk's pairs + 1 lifted columns; streaming lifts them into `buffer`. Throws InputError
  /// for a non-finite lifted value.
  Eigen::Ref<const MatrixX> Columns(const PairChunk& c, MatrixX* buffer) const;
  /// The recorded states x_t of the chunk's columns (pairs + 1 rows).
  Eigen::Ref<const MatrixX> States(const PairChunk& c) const;

  /// Partials in flight at once: a wave of chunks, each summing into its own. Depends on the
  /// dimensions only; bounded so the partials stay near 64 MiB for any lift.
  long Wave() const { return WaveFor(regressors(), p_); }
  static long WaveFor(int regressors, int p);

 private:
  const ConcatenatedDictionary* lift_ = nullptr;
  const ConcatenatedDictionary* input_lift_ = nullptr;
  const std::vector<MatrixX>* states_ = nullptr;
  const std::vector<MatrixX>* inputs_ = nullptr;
  const Snapshots* snapshots_ = nullptr;
  int p_ = 0, q_ = 0, n_ = 0, m_ = 0, delay_ = 0;
  long pairs_ = 0;
  bool distributed_ = false;
  std::vector<PairChunk> chunks_;
  void MakeChunks();
};

namespace chunk_tree {

/// The smallest power of two >= n (1 for n <= 1): the span of the chunk tree's root.
inline size_t Span(size_t n) {
  size_t span = 1;
  while (span < n) span *= 2;
  return span;
}

/// The largest power of two <= n (n >= 1).
inline size_t Floor2(size_t n) {
  size_t p = 1;
  while (2 * p <= n) p *= 2;
  return p;
}

/// Node values of the chunk tree: node (a, size), size a power of two and a % size == 0, covers
/// chunks [a, a + size) ∩ [0, n); its value is its chunk's partial (size 1) or left + right, the
/// right skipped when it holds no chunk. A node of at most a wave of chunks is summed as one
/// parallel wave (its partials in flight at once), a bigger one as its two halves, so memory is a
/// wave of partials plus one per tree level.
template <class T, class Zero, class Add, class Combine>
class Summer {
 public:
  Summer(const LiftedPairs& data, Zero& zero, Add& add, Combine& combine)
      : data_(data), zero_(zero), add_(add), combine_(combine),
        wave_(Floor2(static_cast<size_t>(std::max(1L, data.Wave())))),
        slot_(std::min(wave_, data.chunks().size())), error_(slot_.size()) {}

  /// Node (a, size) with a < the chunk count.
  T Node(size_t a, size_t size) {
    const size_t n = data_.chunks().size();
    if (size > wave_) {
      T left = Node(a, size / 2);
      if (a + size / 2 < n) combine_(&left, Node(a + size / 2, size / 2));
      return left;
    }
    const size_t m = std::min(size, n - a);
    tbb::parallel_for(size_t{0}, m, [&](size_t i) {
      try {
        slot_[i] = zero_();
        const PairChunk& c = data_.chunks()[a + i];
        add_(c, data_.Columns(c, &buffers_.local()), &slot_[i]);
      } catch (...) {
        error_[i] = std::current_exception();
      }
    });
    for (size_t i = 0; i < m; ++i)
      if (error_[i]) std::rethrow_exception(error_[i]);
    for (size_t step = 1; step < m; step *= 2)
      for (size_t i = 0; i + step < m; i += 2 * step) combine_(&slot_[i], slot_[i + step]);
    return std::move(slot_[0]);
  }

 private:
  const LiftedPairs& data_;
  Zero& zero_;
  Add& add_;
  Combine& combine_;
  size_t wave_;
  std::vector<T> slot_;
  std::vector<std::exception_ptr> error_;
  tbb::enumerable_thread_specific<MatrixX> buffers_;
};

}  // namespace chunk_tree

/// Σ over chunks of add(chunk, columns, &partial): chunks in parallel (oneTBB), each into a fresh
/// zero() partial, combined by combine(&a, b) (a += b) in the fixed pairwise tree over chunk
/// indices of chunk_tree::Summer, then added to a zero(). The same bits for any thread count. An
/// exception in a chunk is rethrown after its wave, the first chunk's first, so the message does
/// not depend on the schedule either.
template <class T, class Zero, class Add, class Combine>
T SumOverChunks(const LiftedPairs& data, Zero zero, Add add, Combine combine) {
  T total = zero();
  const size_t n = data.chunks().size();
  if (n == 0) return total;
  chunk_tree::Summer<T, Zero, Add, Combine> summer(data, zero, add, combine);
  combine(&total, summer.Node(0, chunk_tree::Span(n)));
  return total;
}

/// The same sum split over the MPI ranks (core/dist.hpp) when data.distributed(), else
/// SumOverChunks. Each rank sums the tree nodes that tile its block of chunks (dist::Block); rank 0
/// gathers them, completes the tree above them and broadcasts the total, so every rank gets the
/// bits one process gets. pack(t, &v) appends a partial's numbers to v (always as many); unpack(p)
/// rebuilds one from them. Collective when distributed: a failure on any rank (its first chunk's)
/// is every rank's dist::Failure, before any rank waits on another.
template <class T, class Zero, class Add, class Combine, class Pack, class Unpack>
T SumOverChunksOnRanks(const LiftedPairs& data, Zero zero, Add add, Combine combine, Pack pack, Unpack unpack) {
  if (!data.distributed()) return SumOverChunks<T>(data, zero, add, combine);
  const size_t n = data.chunks().size(), span = chunk_tree::Span(n);
  // This rank's numbers: [chunk count, then per node: a, size, the node's partial].
  std::vector<double> mine{static_cast<double>(n)};
  dist::Checked([&] {
    auto [first, last] = dist::MyBlock(n);
    if (last == n) last = span;  // the tree's empty tail belongs to the last block
    chunk_tree::Summer<T, Zero, Add, Combine> summer(data, zero, add, combine);
    for (size_t a = first; a < last && a < n;) {
      size_t size = a == 0 ? span : (a & (~a + 1));  // the largest node starting at a ...
      while (a + size > last) size /= 2;               // ... inside the block
      mine.push_back(static_cast<double>(a));
      mine.push_back(static_cast<double>(size));
      pack(summer.Node(a, size), &mine);
      a += size;
    }
  });
  const std::vector<double> all = dist::GatherToRoot(mine);
  std::vector<double> packed;
  dist::Checked([&] {
    if (!dist::IsRoot()) return;
    // The nodes by (a, size), after checking that every rank read the same chunks.
    const size_t width = [&] {
      std::vector<double> probe;
      pack(zero(), &probe);
      return probe.size();
    }();
    std::map<std::pair<size_t, size_t>, const double*> nodes;
    size_t at = 0;
    for (int rank = 0; rank < dist::Size(); ++rank) {
      KOOPCTL_THROW_UNLESS(all[at] == static_cast<double>(n),
                           "identify: rank " << rank << " holds " << all[at] << " chunks of snapshot pairs, rank 0 "
                                             << n << ": every rank must read the same data");
      ++at;
      const auto [first, last] = dist::Block(n, rank, dist::Size());
      for (size_t a = first; a < std::min(n, last == n ? span : last);) {
        const auto size = static_cast<size_t>(all[at + 1]);
        KOOPCTL_DEMAND(static_cast<size_t>(all[at]) == a && size >= 1);
        nodes[{a, size}] = all.data() + at + 2;
        at += 2 + width;
        a += size;
      }
    }
    KOOPCTL_DEMAND(at == all.size());
    std::function<T(size_t, size_t)> value = [&](size_t a, size_t size) -> T {
      if (const auto it = nodes.find({a, size}); it != nodes.end()) return unpack(it->second);
      KOOPCTL_DEMAND(size > 1);
      T left = value(a, size / 2);
      if (a + size / 2 < n) combine(&left, value(a + size / 2, size / 2));
      return left;
    };
    T total = zero();
    if (n > 0) combine(&total, value(0, span));
    pack(total, &packed);
  });
  return unpack(dist::BroadcastFromRoot(std::move(packed)).data());
}

/// What one pass over the pairs accumulates for the closed-form fits.
struct NormalSums {
  MatrixX gram;   ///< Σ θθᵀ (r x r; lower triangle while summing, full after NormalEquations)
  MatrixX cross;  ///< Σ θ z₊ᵀ (r x p)
  VectorX sum;    ///< Σ θ (r): the standardization's means
  MatrixX zz_first, zz_last;  ///< Σ z zᵀ over each episode's first and last usable sample (with
                              ///< gram's top-left, Σ z zᵀ over all usable samples and over targets)
  MatrixX zx;           ///< output map by least squares only: Σ z xᵀ over all usable samples
  long samples = 0;     ///< usable samples (pairs plus one per episode)
};

/// One pass: the normal equations (Gram by rank-k updates of the lower triangle), the column sums
/// and, with `output_map`, the sums of the least-squares output map.
NormalSums NormalEquations(const LiftedPairs& data, bool output_map);

/// A second pass: Σ |z₊ - Wᵀθ|² over all pairs and, through C, per state.
void Residuals(const LiftedPairs& data, const MatrixX& W, const MatrixX& C, double* sse, VectorX* sse_state);

/// The same from the sums, without a pass: Σ r rᵀ = YᵀY - HᵀW - WᵀH + WᵀGW (p x p, r = z₊ - Wᵀθ),
/// with YᵀY = gram's top-left - zz_first + zz_last. Returns false, leaving the outputs, when
/// cancellation could leave more than kResidualShortcutError of the total or of a state's sum:
/// the first-order rounding bound |δ(Σ r rᵀ)_jl| <= γ v_j v_l (v_j = √(YᵀY)_jj + Σ_a |W_aj| √G_aa,
/// γ = ε (√kChunkPairs + log₂ chunks + √r + 4), the statistical growth of the sums' rounding)
/// must stay below that fraction. `*bound` is the largest bound relative to its sum.
bool ResidualsFromSums(const NormalSums& sums, const MatrixX& W, const MatrixX& C, long chunks, double* sse,
                       VectorX* sse_state, double* bound);
constexpr double kResidualShortcutError = 1e-7;

}  // namespace koopctl::koopman::internal
