#pragma once
// A regenerated output tree against a committed one, within stated tolerances: what
// `koopctl reproduce --compare REF` checks (docs/reproducibility.md says what differs where).
//
//  - The two trees hold the same files (relative paths).
//  - JSON files: the same structure and keys; numbers within tolerance; strings equal, or, for a
//    relative path, naming the same file (a tree written elsewhere refers to the same inputs by
//    another relative path).
//  - Other text (CSV, Markdown, gnuplot scripts): the same lines; in each line the same text
//    between the numbers, and the numbers within tolerance.
//  - PNG figures are not compared: they are rendered from the compared scripts and data, and their
//    bytes depend on the gnuplot and cairo of the machine.
// Numbers a and b agree when |a - b| <= atol + rtol * max(|a|, |b|).

#include <filesystem>
#include <string>
#include <vector>

namespace koopctl::app {

struct Tolerance {
  double rtol = 1e-9;
  double atol = 1e-12;
};

struct TreeComparison {
  long identical = 0;         ///< files with the same bytes
  long within_tolerance = 0;  ///< other bytes, the same values: numbers within tolerance, paths to the same file
  long not_compared = 0;      ///< PNG figures (present in both trees)
  double max_relative = 0;    ///< largest |a - b| / max(|a|, |b|) over the numbers that differ
  std::string max_relative_where;
  /// One line per file that differs beyond tolerance: "path: where: what".
  std::vector<std::string> differences;
  bool ok() const { return differences.empty(); }
};

/// Compares `regenerated` with `reference` (both existing folders).
TreeComparison CompareTrees(const std::filesystem::path& reference, const std::filesystem::path& regenerated,
                            const Tolerance& tolerance = {});

/// "85 files: 61 identical, 6 within tolerance (rtol 1e-09, atol 1e-12), 18 figures not compared;
/// 0 differ"
std::string Summary(const TreeComparison& c, const Tolerance& tolerance);

}  // namespace koopctl::app
