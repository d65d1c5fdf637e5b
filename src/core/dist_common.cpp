// The parts of core/dist.hpp that are the same with and without MPI.

#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::dist {

std::pair<std::size_t, std::size_t> Block(std::size_t n, int rank, int size) {
  KOOPCTL_DEMAND(size >= 1 && rank >= 0 && rank < size);
  const auto r = static_cast<std::size_t>(rank), s = static_cast<std::size_t>(size);
  const std::size_t base = n / s, extra = n % s;
  const std::size_t first = r * base + std::min(r, extra);
  return {first, first + base + (r < extra ? 1 : 0)};
}

int StatusOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError&) {
    return 2;
  } catch (const Failure& e) {
    return e.status();
  } catch (...) {
    return 1;
  }
}

// As src/cli/main.cpp prints each kind.
std::string MessageOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return e.what();
  } catch (const Failure& e) {
    return e.what();
  } catch (const RunError& e) {
    return BoundMessage(e.what());
  } catch (const std::exception& e) {
    return "koopctl: " + BoundMessage(e.what());
  } catch (...) {
    return "koopctl: unknown error";
  }
}

}  // namespace koopctl::dist
