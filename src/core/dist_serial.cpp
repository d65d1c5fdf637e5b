// core/dist.hpp without MPI: one process, rank 0 of 1.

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

std::vector<double> GatherToRoot(const std::vector<double>& local) { return local; }
std::vector<double> SumInRankOrder(const std::vector<double>& values) { return values; }
std::vector<double> BroadcastFromRoot(std::vector<double> values) { return values; }

void Abort(int status) { std::exit(status); }

}  // namespace koopctl::dist
