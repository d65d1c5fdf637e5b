#pragma once
// Atomic outputs. A command stages every file it writes in an OutputSet; nothing appears at the
// destination until Commit(), which writes each file to a temporary name in the destination
// folder (same file system), flushes it, then renames all of them into place. A command that
// fails before Commit() leaves no output, and an interrupted write never leaves a truncated file
// under the final name.

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::io {

class OutputSet {
 public:
  void Add(std::filesystem::path path, std::string content);
  void AddJson(std::filesystem::path path, const Json& json);
  /// Creates missing folders and moves every staged file into place. Throws RunError on I/O
  /// failure (already renamed files stay; temporaries are removed).
  void Commit();
  /// The staged files, in the order they were added.
  const std::vector<std::pair<std::filesystem::path, std::string>>& files() const { return files_; }

 private:
  std::vector<std::pair<std::filesystem::path, std::string>> files_;
};

/// Pretty JSON with a trailing newline; numbers as shortest round-trip decimals (deterministic).
std::string DumpJson(const Json& json);

}  // namespace koopctl::io
