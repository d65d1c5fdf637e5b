// core/dist.hpp over MPI (OpenMPI, MPICH or any MPI-3 library), on MPI_COMM_WORLD.

// The C API only: the deprecated C++ bindings would come in with <mpi.h> otherwise.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>

#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::dist {
namespace {

bool started = false;  // this process called MPI_Init_thread
int rank = 0, size = 1;

// Launched by an MPI launcher: OpenMPI's mpirun (OMPI_COMM_WORLD_SIZE), a PMIx launcher such as
// srun --mpi=pmix (PMIX_RANK), or a PMI-1/2 one such as MPICH's hydra or srun --mpi=pmi2
// (PMI_RANK, PMI_SIZE). A plain `koopctl` is not, and then never starts MPI (an MPI singleton
// would cost start-up time and may print warnings for nothing).
bool Launched() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

int Count(std::size_t n) {
  KOOPCTL_DEMAND(n <= static_cast<std::size_t>(INT_MAX));
  return static_cast<int>(n);
}

}  // namespace

Session::Session(int* argc, char*** argv) {
  if (!Launched()) return;
  int provided = 0;
  // Only the main thread calls MPI (oneTBB's workers never do).
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}

Session::~Session() {
  if (!started) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

bool Built() { return true; }
int Rank() { return rank; }
int Size() { return size; }

namespace {

// Every rank throws rank `first`'s failure (`local` on that rank): its message and status.
[[noreturn]] void ThrowFrom(int first, const std::exception_ptr& local) {
  std::string message;
  int header[2] = {0, 0};  // status, message length
  if (rank == first) {
    message = MessageOf(local);
    header[0] = StatusOf(local);
    header[1] = Count(message.size());
  }
  MPI_Bcast(header, 2, MPI_INT, first, MPI_COMM_WORLD);
  message.resize(static_cast<std::size_t>(header[1]));
  MPI_Bcast(message.data(), header[1], MPI_CHAR, first, MPI_COMM_WORLD);
  throw Failure(message, header[0], first);
}

}  // namespace

void Check(const std::exception_ptr& local) {
  if (size == 1) {
    if (local) std::rethrow_exception(local);
    return;
  }
  int mine = local ? rank : size, first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size) return;
  ThrowFrom(first, local);
}

void CheckFirst(const std::exception_ptr& local, std::size_t item) {
  if (size == 1) {
    if (local) std::rethrow_exception(local);
    return;
  }
  // MPI_MINLOC: the lowest item, and the lowest rank among ranks with that item.
  struct {
    int item, rank;
  } mine{local ? Count(std::min<std::size_t>(item, INT_MAX - 1)) : INT_MAX, rank}, first{INT_MAX, 0};
  MPI_Allreduce(&mine, &first, 1, MPI_2INT, MPI_MINLOC, MPI_COMM_WORLD);
  if (first.item == INT_MAX) return;
  ThrowFrom(first.rank, local);
}

std::vector<double> GatherToRoot(const std::vector<double>& local) {
  if (size == 1) return local;
  const int mine = Count(local.size());
  std::vector<int> counts(rank == 0 ? static_cast<std::size_t>(size) : 0), offsets(counts.size());
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = Count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<double> all(total);
  Count(total);
  MPI_Gatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0,
              MPI_COMM_WORLD);
  return all;
}

std::vector<double> GatherToAll(const std::vector<double>& local) {
  if (size == 1) return local;
  const int mine = Count(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(counts.size());
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = Count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<double> all(total);
  Count(total);
  MPI_Allgatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

std::vector<double> SumInRankOrder(const std::vector<double>& values) {
  if (size == 1) return values;
  const std::vector<double> all = GatherToRoot(values);
  std::vector<double> sum(values.size(), 0.0);
  if (rank == 0) {
    KOOPCTL_DEMAND(all.size() == values.size() * static_cast<std::size_t>(size));
    sum.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(values.size()));
    for (int r = 1; r < size; ++r) {
      const double* part = all.data() + static_cast<std::size_t>(r) * values.size();
      for (std::size_t i = 0; i < values.size(); ++i) sum[i] += part[i];
    }
  }
  MPI_Bcast(sum.data(), Count(sum.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return sum;
}

std::vector<double> BroadcastFromRoot(std::vector<double> values) {
  if (size == 1) return values;
  // The length as a double: exact below 2^53, and one datatype for both broadcasts.
  double length = static_cast<double>(values.size());
  MPI_Bcast(&length, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  values.resize(static_cast<std::size_t>(length));
  MPI_Bcast(values.data(), Count(values.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return values;
}

// The count lives on rank 0 in an MPI_Win_allocate window (shared memory on one node, so the
// fetch-and-add needs no help from rank 0; across nodes rank 0's own calls make progress). An
// epoch of lock_all covers the whole dealing.
struct Dealer::Window {
  MPI_Win win = MPI_WIN_NULL;
  long* count = nullptr;
};

Dealer::Dealer(std::size_t n, std::size_t chunk) : n_(n), chunk_(std::max<std::size_t>(1, chunk)) {
  if (size == 1) return;
  KOOPCTL_DEMAND(n <= static_cast<std::size_t>(INT_MAX) && chunk_ <= static_cast<std::size_t>(INT_MAX));
  window_ = std::make_unique<Window>();
  MPI_Win_allocate(rank == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD,
                   &window_->count, &window_->win);
  if (rank == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_->win);
    *window_->count = 0;
    MPI_Win_unlock(0, window_->win);
  }
  MPI_Barrier(MPI_COMM_WORLD);  // the count is 0 before any rank takes from it
  MPI_Win_lock_all(0, window_->win);
}

Dealer::~Dealer() {
  if (!window_) return;
  MPI_Win_unlock_all(window_->win);
  MPI_Win_free(&window_->win);
}

std::optional<std::pair<std::size_t, std::size_t>> Dealer::Next() {
  std::size_t first = next_;
  if (window_) {
    const long add = static_cast<long>(chunk_);
    long got = 0;
    MPI_Fetch_and_op(&add, &got, MPI_LONG, 0, 0, MPI_SUM, window_->win);
    MPI_Win_flush(0, window_->win);
    first = static_cast<std::size_t>(got);
  }
  if (first >= n_) return std::nullopt;
  const std::size_t last = std::min(n_, first + chunk_);
  if (!window_) next_ = last;
  return std::make_pair(first, last);
}

void Dealer::Stop() {
  next_ = n_;
  if (!window_) return;
  // Past the end for every later Next (n_ and chunk_ are at most INT_MAX: no overflow).
  const long add = static_cast<long>(n_) + 1;
  long got = 0;
  MPI_Fetch_and_op(&add, &got, MPI_LONG, 0, 0, MPI_SUM, window_->win);
  MPI_Win_flush(0, window_->win);
}

void Abort(int status) {
  if (size > 1) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

}  // namespace koopctl::dist
