#pragma once
// Distributed runs: the few MPI operations koopctl uses, behind one small interface so that no
// other file includes <mpi.h> and every command runs unchanged without MPI.
//
// Built with MPI (CMake option KOOPCTL_MPI, on when find_package(MPI) finds it) the functions
// below call MPI on MPI_COMM_WORLD; built without it (src/core/dist_serial.cpp) they are the
// one-process case. Even when built with MPI, MPI is started only when the process was launched
// by an MPI launcher (mpirun, mpiexec, Slurm's srun: their environment says so); a plain
// `koopctl ...` never initializes MPI and is rank 0 of 1.
//
// A distributed command splits its work by index (Block), evaluates its own part, then calls
// Check at each point where ranks meet, before any collective that could otherwise wait on a rank
// that failed: Check agrees on the failure of the lowest failing rank, and every rank throws it
// (dist::Failure, with that rank's one-line message and exit status). Rank 0 alone writes
// outputs, after the last Check, so a failure anywhere writes nothing. A failure outside such a
// region (a crash, an exception between Checks) ends every rank through Abort (MPI_Abort), so
// that no rank waits forever in a collective.

#include <cstddef>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace koopctl::dist {

/// Starts MPI for the life of the object when built with MPI and launched by an MPI launcher
/// (else does nothing); MPI_Finalize on destruction. One per process, in main().
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

/// True when koopctl was built with MPI.
bool Built();
/// This process's rank and the number of ranks: 0 and 1 when MPI is not running.
int Rank();
int Size();
inline bool IsRoot() { return Rank() == 0; }

/// The contiguous share [first, last) of n items that `rank` of `size` owns: blocks of n / size,
/// the first n % size ranks one more. Concatenated in rank order, the shares are 0..n-1.
std::pair<std::size_t, std::size_t> Block(std::size_t n, int rank, int size);
inline std::pair<std::size_t, std::size_t> MyBlock(std::size_t n) { return Block(n, Rank(), Size()); }

/// A failure agreed by every rank: the message (one line, as the CLI prints it) and the exit
/// status of the rank that failed first (lowest rank).
class Failure : public std::runtime_error {
 public:
  Failure(const std::string& message, int status, int rank)
      : std::runtime_error(message), status_(status), rank_(rank) {}
  int status() const { return status_; }
  int rank() const { return rank_; }

 private:
  int status_, rank_;
};

/// The exit status the CLI gives an exception: InputError 2, anything else 1.
int StatusOf(const std::exception_ptr& error);
/// The one line the CLI prints for an exception.
std::string MessageOf(const std::exception_ptr& error);

/// Collective (every rank must call it, at the same point). `local` is this rank's failure or
/// null. With one rank, rethrows `local` unchanged; with several, if any rank failed, every rank
/// throws Failure with the lowest failing rank's message and status.
void Check(const std::exception_ptr& local);

/// Check for work dealt by item (Dealer): `item` is the index of the item `local` failed on.
/// Every rank throws the failure of the lowest item (ties: the lowest rank). Items are dealt in
/// increasing order, so every item below the lowest failing one was dealt and run: the failure
/// reported is the one a single process, which stops at its first failing item, reports.
void CheckFirst(const std::exception_ptr& local, std::size_t item);

/// Runs `work` on this rank and then Check: every rank returns, or every rank throws.
template <class Work>
void Checked(Work&& work) {
  std::exception_ptr error;
  try {
    work();
  } catch (...) {
    error = std::current_exception();
  }
  Check(error);
}

/// Collective: each rank's values concatenated in rank order, on rank 0; other ranks get {}.
std::vector<double> GatherToRoot(const std::vector<double>& local);

/// Collective: each rank's values concatenated in rank order, on every rank (data moved only,
/// no arithmetic).
std::vector<double> GatherToAll(const std::vector<double>& local);

/// Collective: element-wise sum of `values` (same length on every rank) in rank order, on every
/// rank. The reduction is done by rank 0 in rank order (not MPI_Allreduce, whose order is the
/// library's), so the bits do not depend on the MPI implementation.
std::vector<double> SumInRankOrder(const std::vector<double>& values);

/// Collective: rank 0's `values` (any length) on every rank.
std::vector<double> BroadcastFromRoot(std::vector<double> values);

/// Deals the items 0..n-1 to the ranks in chunks of `chunk` consecutive items, first come first
/// served: a rank that finishes its chunk early takes the next one, so that ranks that are
/// slower (rank 0's extra work, a busier core, cheaper or dearer items) share the work by speed.
/// Which rank evaluates an item depends on timing; a command that keeps each item's result by
/// its index writes the same bytes whatever the dealing. Over MPI the count is one integer in an
/// MPI window on rank 0, taken by an atomic fetch-and-add (MPI_Fetch_and_op, passive target).
///
/// The constructor and the destructor are collective (every rank, at the same point; the
/// destructor after the Check that follows the dealing, which every rank passes or throws from).
/// Next and Stop are not, and only the main thread calls them.
class Dealer {
 public:
  Dealer(std::size_t n, std::size_t chunk);
  ~Dealer();
  Dealer(const Dealer&) = delete;
  Dealer& operator=(const Dealer&) = delete;
  /// The next chunk [first, last), or nothing when every item has been dealt (or Stop called).
  std::optional<std::pair<std::size_t, std::size_t>> Next();
  /// Deals nothing more, to any rank: a rank that failed calls it so that the others stop
  /// evaluating items whose results would be thrown away, and meet it at the Check sooner.
  void Stop();

 private:
  struct Window;
  std::size_t n_, chunk_, next_ = 0;  // next_: the count itself when one rank runs
  std::unique_ptr<Window> window_;
};

/// Ends the whole run with `status`: MPI_Abort when several ranks run, else std::exit.
[[noreturn]] void Abort(int status);

}  // namespace koopctl::dist
