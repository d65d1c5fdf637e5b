#pragma once
// Shared by the libFuzzer targets: bad input must end as koopctl::InputError (exit 2 in the CLI);
// any other exception, a crash, or a sanitizer report is a finding.

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "koopctl/core/error.hpp"

namespace koopctl::fuzz {

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The input as a file that readers open by path, in memory (memfd): no disk traffic per run.
class MemoryFile {
 public:
  MemoryFile(const uint8_t* data, size_t size) : fd_(::memfd_create("koopctl_fuzz", MFD_CLOEXEC)) {
    for (size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

/// Runs `body`; an InputError is the expected outcome of bad input.
template <class F>
void ExpectInputErrorOnly(F&& body) {
  try {
    body();
  } catch (const InputError&) {
  }
}

}  // namespace koopctl::fuzz
