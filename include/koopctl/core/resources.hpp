#pragma once
// Memory bounds checked before allocation. A command estimates what a run will hold in memory
// (trajectory rows, collected samples, lifted snapshot matrices) and refuses, as bad input, a run
// whose estimate exceeds the budget, instead of being killed by the kernel hours later:
//
//   CheckMemory(rows * bytes_per_row, "problems/p.json: collect", "8 episodes x 1e7 samples");
//   -> "problems/p.json: collect: 8 episodes x 1e7 samples need about 12.5 GiB, more than the
//       memory budget of 7.8 GiB (half of physical memory; set KOOPCTL_MEMORY_LIMIT to change it)"
//
// The budget is KOOPCTL_MEMORY_LIMIT when set (bytes, or a number with a K, M, G or T suffix in
// powers of 1024: "512M", "2.5G"), else half of the physical memory.

#include <string>

namespace koopctl {

struct MemoryBudget {
  double bytes = 0;
  std::string origin;  ///< "KOOPCTL_MEMORY_LIMIT=2G" or "half of physical memory"
};

/// Reads the environment each call. Throws InputError for a malformed KOOPCTL_MEMORY_LIMIT.
MemoryBudget CurrentMemoryBudget();

/// Parses a KOOPCTL_MEMORY_LIMIT value; throws InputError naming the variable.
double ParseMemorySize(const std::string& text);

/// Throws InputError "where: what need(s) about X, more than the memory budget of Y (origin)"
/// when `bytes` exceeds the budget (or is not finite).
void CheckMemory(double bytes, const std::string& where, const std::string& what);

/// "1.5 GiB", "640 MiB", "12 KiB", "100 B".
std::string FormatBytes(double bytes);

/// Eigen cuts its matrix products (GEMM, the Gram's rank updates) into blocks sized from the CPU's
/// cache sizes, which it reads with CPUID at run time. The depth of a block sets the order in
/// which a long dot product is summed, so the same binary gives other last bits on a CPU with
/// another L1 or L2 size, and an ill-conditioned fit turns those into 1e-10 relative differences
/// in a model (docs/reproducibility.md). This fixes the sizes Eigen assumes (48 KiB, 1 MiB,
/// 32 MiB), whatever the CPU. The CLI and the Python module call it at start; a C++ program that
/// needs the CLI's bits calls it once before its first product.
void FixEigenBlocking();

}  // namespace koopctl
