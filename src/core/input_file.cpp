#include "koopctl/core/input_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "koopctl/core/error.hpp"
#include "koopctl/core/resources.hpp"

namespace koopctl {
namespace {

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// An open descriptor of a regular file, closed on scope exit.
class RegularFile {
 public:
  explicit RegularFile(const std::filesystem::path& path) : path_(path) {
    // O_NONBLOCK: opening a FIFO that has no writer must not wait for one.
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    KOOPCTL_THROW_UNLESS(fd_ >= 0, path.string() << ": cannot open the file: " << std::strerror(errno));
    struct stat info {};
    if (::fstat(fd_, &info) != 0) info.st_mode = 0;
    if (!S_ISREG(info.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      KOOPCTL_THROW(path.string() << ": is " << KindOf(info.st_mode) << "; expected a regular file");
    }
    size_ = static_cast<std::uintmax_t>(info.st_size);
  }
  ~RegularFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;

  std::uintmax_t size() const { return size_; }
  int fd() const { return fd_; }
  int Release() { return std::exchange(fd_, -1); }

  std::string ReadAll() const {
    CheckMemory(static_cast<double>(size_), path_.string(), "reading the file");
    std::string out(static_cast<size_t>(size_), '\0');
    size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::read(fd_, out.data() + done, out.size() - done);
      if (n < 0 && errno == EINTR) continue;
      KOOPCTL_THROW_UNLESS(n >= 0, path_.string() << ": cannot read the file: " << std::strerror(errno));
      if (n == 0) break;  // shrank while being read: take what is there
      done += static_cast<size_t>(n);
    }
    out.resize(done);
    return out;
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uintmax_t size_ = 0;
};

}  // namespace

void RequireRegularFile(const std::filesystem::path& path) { RegularFile file(path); }

InputFileMap::InputFileMap(const std::filesystem::path& path) {
  RegularFile file(path);
  CheckMemory(static_cast<double>(file.size()), path.string(), "reading the file");
  if (file.size() > 0) {
    void* map = ::mmap(nullptr, static_cast<size_t>(file.size()), PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd(), 0);
    if (map != MAP_FAILED) {
      map_ = map, map_size_ = static_cast<size_t>(file.size());
      text_ = std::string_view(static_cast<const char*>(map_), map_size_);
      return;
    }
  }
  read_ = file.ReadAll();
  text_ = read_;
}

InputFileMap::~InputFileMap() {
  if (map_) ::munmap(map_, map_size_);
}

InputFileStream::InputFileStream(const std::filesystem::path& path) : path_(path), fd_(RegularFile(path).Release()) {}

InputFileStream::~InputFileStream() { ::close(fd_); }

size_t InputFileStream::ReadMore(std::string* out, size_t n) {
  const size_t start = out->size();
  out->resize(start + n);
  size_t done = 0;
  while (done < n) {
    const ssize_t got = ::read(fd_, out->data() + start + done, n - done);
    if (got < 0 && errno == EINTR) continue;
    KOOPCTL_THROW_UNLESS(got >= 0, path_.string() << ": cannot read the file: " << std::strerror(errno));
    if (got == 0) break;
    done += static_cast<size_t>(got);
  }
  out->resize(start + done);
  return done;
}

std::uintmax_t InputFileSize(const std::filesystem::path& path) { return RegularFile(path).size(); }

std::string ReadInputFile(const std::filesystem::path& path) { return RegularFile(path).ReadAll(); }

}  // namespace koopctl
