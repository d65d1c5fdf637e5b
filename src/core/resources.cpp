#include "koopctl/core/resources.hpp"

#include <unistd.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "koopctl/core/error.hpp"

namespace koopctl {

double ParseMemorySize(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  std::string suffix(end == nullptr ? "" : end);
  suffix.erase(0, suffix.find_first_not_of(' '));
  double scale = 0;
  if (suffix.empty() || suffix == "B") scale = 1;
  else if (suffix == "K" || suffix == "k" || suffix == "KiB") scale = 1024.0;
  else if (suffix == "M" || suffix == "MiB") scale = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "GiB") scale = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "TiB") scale = 1024.0 * 1024 * 1024 * 1024;
  const bool ok = end != text.c_str() && scale > 0 && std::isfinite(value) && value > 0;
  KOOPCTL_THROW_UNLESS(ok, "KOOPCTL_MEMORY_LIMIT=" << text
                                                   << ": expected a positive size in bytes, optionally with a "
                                                      "K, M, G or T suffix (e.g. 512M, 4G)");
  return value * scale;
}

MemoryBudget CurrentMemoryBudget() {
  if (const char* env = std::getenv("KOOPCTL_MEMORY_LIMIT"); env && *env) {
    return {ParseMemorySize(env), std::string("KOOPCTL_MEMORY_LIMIT=") + env};
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  // Half: the estimate counts the large arrays only, and the machine runs other things too.
  const double physical = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page)
                                                : 8.0 * 1024 * 1024 * 1024;
  return {physical / 2, "half of physical memory; set KOOPCTL_MEMORY_LIMIT to change it"};
}

std::string FormatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (u < 6 && std::abs(bytes) >= 1024) {
    bytes /= 1024;
    ++u;
  }
  std::ostringstream s;
  s.precision(bytes < 10 ? 2 : 3);
  s << bytes << " " << units[u];
  return s.str();
}

void CheckMemory(double bytes, const std::string& where, const std::string& what) {
  const MemoryBudget budget = CurrentMemoryBudget();
  if (std::isfinite(bytes) && bytes <= budget.bytes) return;
  KOOPCTL_THROW(where << ": " << what << " would need about "
                      << (std::isfinite(bytes) ? FormatBytes(bytes) : std::string("more than can be counted"))
                      << ", more than the memory budget of " << FormatBytes(budget.bytes) << " ("
                      << budget.origin << ")");
}

void FixEigenBlocking() {
  // The sizes of the machine the committed results were made on: blocks of the same depth, so
  // the same bits as before this was fixed.
  constexpr std::ptrdiff_t kL1 = 48 * 1024, kL2 = 1024 * 1024, kL3 = 32 * 1024 * 1024;
  Eigen::setCpuCacheSizes(kL1, kL2, kL3);
}

}  // namespace koopctl
