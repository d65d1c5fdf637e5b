#include "koopctl/io/output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "koopctl/core/error.hpp"

namespace koopctl::io {
namespace fs = std::filesystem;

namespace {

/// The path with symlinks resolved as far as it exists, absolute, without `.`/`..` or a trailing
/// separator.
fs::path RealPath(const fs::path& path) {
  std::error_code ec;
  fs::path real = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) real = fs::absolute(path).lexically_normal();
  if (!real.has_filename() && real.has_parent_path() && real != real.root_path()) real = real.parent_path();
  return real;
}

/// True if `folder` is `file` or one of its ancestors (component-wise, so /a/b does not contain
/// /a/bc).
bool ContainsOrEquals(const fs::path& folder, const fs::path& file) {
  auto f = folder.begin(), x = file.begin();
  for (; f != folder.end(); ++f, ++x) {
    if (f->empty()) continue;  // a trailing separator
    if (x == file.end() || *f != *x) return false;
  }
  return true;
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

/// Writes `content` to `path` (created or truncated) and fsyncs it; false on any failure.
bool WriteDurably(const fs::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      return false;
    }
    written += static_cast<size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  return ::close(fd) == 0 && synced;
}

}  // namespace

void GuardOutputs(const std::vector<fs::path>& inputs, const std::vector<fs::path>& outputs) {
  for (const auto& out : outputs) {
    const fs::path real_out = RealPath(out);
    for (const auto& in : inputs) {
      const fs::path real_in = RealPath(in);
      KOOPCTL_THROW_UNLESS(real_in != real_out && !SameFile(in, out),
                           "--out " << out.string() << ": is the input " << in.string()
                                    << "; expected an output path that is not an input");
      KOOPCTL_THROW_UNLESS(!ContainsOrEquals(real_out, real_in),
                           "--out " << out.string() << ": contains the input " << in.string()
                                    << "; expected an output folder that holds no input");
    }
  }
}

void OutputSet::Add(fs::path path, std::string content) {
  files_.emplace_back(std::move(path), std::move(content));
}

void OutputSet::AddJson(fs::path path, const Json& json) {
  Add(std::move(path), DumpJson(json));
}

void OutputSet::Commit() {
  std::vector<std::pair<fs::path, fs::path>> staged;
  const auto cleanup = [&staged] {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : staged) fs::remove(tmp, ignored);
  };
  for (const auto& [path, content] : files_) {
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    if (ec) {
      cleanup();
      throw RunError(path.parent_path().string() + ": cannot create the folder: " + ec.message());
    }
    // Hidden, and named after the process, so that two commands writing the same folder do not
    // collide and a leftover from a killed one is recognisable.
    std::string name = ".";
    name += path.filename().string();
    name += ".koopctl-tmp-";
    name += std::to_string(::getpid());
    const fs::path tmp = path.parent_path() / name;
    if (!WriteDurably(tmp, content)) {
      const std::string why = std::strerror(errno);
      staged.emplace_back(tmp, path);
      cleanup();
      throw RunError(path.string() + ": cannot write the file: " + why);
    }
    staged.emplace_back(tmp, path);
  }
  for (const auto& [tmp, final_path] : staged) {
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) {
      cleanup();
      throw RunError(final_path.string() + ": cannot move the file into place: " + ec.message());
    }
  }
  files_.clear();
}

std::string DumpJson(const Json& json) { return json.dump(2) + "\n"; }

}  // namespace koopctl::io
