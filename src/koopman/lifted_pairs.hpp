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
// SumOverChunks fixes the summation order by the data alone: chunks of kChunkPairs, in waves whose
// size depends only on the problem's dimensions; each chunk sums into its own partial, the wave's
// partials are added in a fixed pairwise tree over chunk indices, and the waves in order.

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <exception>
#include <vector>

#include "fit.hpp"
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
  std::vector<PairChunk> chunks_;
  void MakeChunks();
};

/// Σ over chunks of add(chunk, columns, &partial): chunks in parallel (oneTBB), each into a fresh
/// zero() partial, combined by combine(&a, b) (a += b) in the fixed tree of the header. The same
/// bits for any thread count. An exception in a chunk is rethrown after its wave, the first chunk's
/// first, so the message does not depend on the schedule either.
template <class T, class Zero, class Add, class Combine>
T SumOverChunks(const LiftedPairs& data, Zero zero, Add add, Combine combine) {
  const std::vector<PairChunk>& chunks = data.chunks();
  T total = zero();
  const size_t wave = static_cast<size_t>(data.Wave());
  std::vector<T> slot(std::min(wave, chunks.size()));
  std::vector<std::exception_ptr> error(slot.size());
  tbb::enumerable_thread_specific<MatrixX> buffers;
  for (size_t w0 = 0; w0 < chunks.size(); w0 += wave) {
    const size_t n = std::min(wave, chunks.size() - w0);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) {
      try {
        slot[i] = zero();
        const PairChunk& c = chunks[w0 + i];
        add(c, data.Columns(c, &buffers.local()), &slot[i]);
      } catch (...) {
        error[i] = std::current_exception();
      }
    });
    for (size_t i = 0; i < n; ++i)
      if (error[i]) std::rethrow_exception(error[i]);
    for (size_t step = 1; step < n; step *= 2)
      for (size_t i = 0; i + step < n; i += 2 * step) combine(&slot[i], slot[i + step]);
    combine(&total, slot[0]);
  }
  return total;
}

/// What one pass over the pairs accumulates for the closed-form fits.
struct NormalSums {
  MatrixX gram;   ///< Σ θθᵀ (r x r; lower triangle while summing, full after NormalEquations)
  MatrixX cross;  ///< Σ θ z₊ᵀ (r x p)
  VectorX sum;    ///< Σ θ (r): the standardization's means
  MatrixX zz_last, zx;  ///< output map by least squares only: Σ z zᵀ over each episode's last
                        ///< usable sample (the rest is gram's top-left), Σ z xᵀ over all usable
  long samples = 0;     ///< usable samples (pairs plus one per episode)
};

/// One pass: the normal equations (Gram by rank-k updates of the lower triangle), the column sums
/// and, with `output_map`, the sums of the least-squares output map.
NormalSums NormalEquations(const LiftedPairs& data, bool output_map);

/// A second pass: Σ |z₊ - Wᵀθ|² over all pairs and, through C, per state.
void Residuals(const LiftedPairs& data, const MatrixX& W, const MatrixX& C, double* sse, VectorX* sse_state);

}  // namespace koopctl::koopman::internal
