#pragma once
// Opening input files: only regular files are read. A directory, a FIFO, a device or a socket
// named as an input is refused with what it is ("data.csv: is a directory, expected a regular
// file") instead of hanging on a FIFO, reading /dev/zero until memory runs out, or failing later
// with a misleading "no header row". Files are opened non-blocking and checked with fstat on the
// open descriptor, so that the check and the read see the same file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace koopctl {

/// Throws InputError naming `path` unless it is (or links to) an existing regular file.
void RequireRegularFile(const std::filesystem::path& path);

/// The whole content of a regular file. Throws InputError naming the file when it is missing, not
/// a regular file, or larger than the memory budget (core/resources.hpp).
std::string ReadInputFile(const std::filesystem::path& path);

/// The content of a regular file mapped read-only (MAP_POPULATE: the pages are read in at once,
/// not faulted in one by one), checked as ReadInputFile checks it; read into memory where the file
/// cannot be mapped. The text lives as long as the object. Inputs are written whole and renamed
/// into place (io/output.hpp), so a mapped file does not shrink under its reader.
class InputFileMap {
 public:
  explicit InputFileMap(const std::filesystem::path& path);
  ~InputFileMap();
  InputFileMap(const InputFileMap&) = delete;
  InputFileMap& operator=(const InputFileMap&) = delete;
  std::string_view text() const { return text_; }

 private:
  void* map_ = nullptr;
  size_t map_size_ = 0;
  std::string read_;  // where mapping failed
  std::string_view text_;
};

/// A regular file read front to back in pieces, checked as RequireRegularFile checks it.
class InputFileStream {
 public:
  explicit InputFileStream(const std::filesystem::path& path);
  ~InputFileStream();
  InputFileStream(const InputFileStream&) = delete;
  InputFileStream& operator=(const InputFileStream&) = delete;
  /// Appends up to `n` more bytes of the file to `out`; returns how many (0: the end of the file).
  size_t ReadMore(std::string* out, size_t n);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// Size in bytes of a regular file (checked as RequireRegularFile does).
std::uintmax_t InputFileSize(const std::filesystem::path& path);

}  // namespace koopctl
