// core/dist.hpp without MPI: one process, rank 0 of 1.

#include <algorithm>
#include <cstdlib>

#include "koopctl/core/dist.hpp"

namespace koopctl::dist {

Session::Session(int*, char***) {}
Session::~Session() = default;
bool Built() { return false; }
int Rank() { return 0; }
int Size() { return 1; }

void Check(const std::exception_ptr& local) {
  if (local) std::rethrow_exception(local);
}

void CheckFirst(const std::exception_ptr& local, std::size_t) { Check(local); }

std::vector<double> GatherToRoot(const std::vector<double>& local) { return local; }
std::vector<double> GatherToAll(const std::vector<double>& local) { return local; }
std::vector<double> SumInRankOrder(const std::vector<double>& values) { return values; }
std::vector<double> BroadcastFromRoot(std::vector<double> values) { return values; }

struct Dealer::Window {};
Dealer::Dealer(std::size_t n, std::size_t chunk) : n_(n), chunk_(std::max<std::size_t>(1, chunk)) {}
Dealer::~Dealer() = default;
std::optional<std::pair<std::size_t, std::size_t>> Dealer::Next() {
  if (next_ >= n_) return std::nullopt;
  const std::size_t first = next_;
  next_ = std::min(n_, first + chunk_);
  return std::make_pair(first, next_);
}
void Dealer::Stop() { next_ = n_; }

void Abort(int status) { std::exit(status); }

}  // namespace koopctl::dist
