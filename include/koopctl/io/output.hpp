#pragma once
// Outputs that never destroy input and never appear half-written.
//
// GuardOutputs: every command calls it before it does any work, with the files it reads and the
// paths it will write. An output that is one of the inputs, or a folder that contains one, is
// refused (InputError, exit 2): `identify d.csv --out d.csv` would otherwise replace the training
// data with the model. Paths are compared as real paths (std::filesystem::weakly_canonical), so
// symlinks, `..` and `./` count; existing files are also compared by identity (hard links).
//
// OutputSet: a command stages every file it writes; nothing appears at the destination until
// Commit(), which writes each file to a hidden temporary name in the destination folder (same
// file system), flushes and fsyncs it, then renames all of them into place, in the order they were
// added, and fsyncs the folders. rename(2) replaces a file atomically, so a process killed at any
// moment (even SIGKILL) leaves every destination file whole: old or new, never truncated.
//
// A set of files cannot be swapped as a unit in a folder that may hold other files, so the last
// file added is the set's mark: commands add their index file last (simulate report.json, tune
// tune.json, select select.json, identify the model, collect the data CSV). Commit removes the old
// mark before it moves any file and moves the new mark last. Whenever the mark is present, every
// file of its set is from the same commit as the mark; a kill between the first and the last
// rename leaves no mark (each file still whole, old or new). A kill during the writes can leave
// a hidden `.NAME.koopctl-tmp-PID` file behind.

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::io {

/// Throws InputError naming both paths if an output is one of the inputs or a folder containing
/// one. `outputs` are files or folders (for a folder output, pass the folder). Call it before
/// reading anything expensive, and again when more inputs become known (files a problem refers to).
void GuardOutputs(const std::vector<std::filesystem::path>& inputs,
                  const std::vector<std::filesystem::path>& outputs);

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
