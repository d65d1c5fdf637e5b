#include "koopctl/core/error.hpp"

namespace koopctl::internal {

void ThrowDemandFailure(const char* condition, const char* file, int line) {
  std::ostringstream msg;
  msg << "failed invariant '" << condition << "' at " << file << ":" << line;
  throw LogicError(msg.str());
}

}  // namespace koopctl::internal
