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

/// Collective: element-wise sum of `values` (same length on every rank) in rank order, on every
/// rank. The reduction is done by rank 0 in rank order (not MPI_Allreduce, whose order is the
/// library's), so the bits do not depend on the MPI implementation.
std::vector<double> SumInRankOrder(const std::vector<double>& values);

/// Collective: rank 0's `values` (any length) on every rank.
std::vector<double> BroadcastFromRoot(std::vector<double> values);

/// Ends the whole run with `status`: MPI_Abort when several ranks run, else std::exit.
[[noreturn]] void Abort(int status);

}  // namespace koopctl::dist
