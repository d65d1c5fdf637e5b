#include "koopctl/report/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "koopctl/core/error.hpp"

namespace koopctl::report {

std::string GnuplotProgram() {
  const char* env = std::getenv("KOOPCTL_GNUPLOT");
  return env != nullptr && *env != '\0' ? env : "gnuplot";
}

GnuplotRun RunGnuplot(const std::filesystem::path& dir, const std::vector<std::string>& args) {
  const std::string program = GnuplotProgram();
  // Everything the child needs is built before fork(): after it only async-signal-safe calls.
  std::vector<std::string> owned{program};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();

  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) return {127, std::string("cannot create a pipe: ") + std::strerror(errno)};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    return {127, std::string("cannot fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    // A fork+exec rather than std::system: no shell, so folder and file names need no quoting.
    const int null_fd = ::open("/dev/null", O_RDWR);
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
    ::dup2(pipe_fd[1], 2);
    ::close(pipe_fd[0]);
    if (::chdir(cwd.c_str()) != 0) {
      static const char kMsg[] = "cannot enter the working folder\n";
      [[maybe_unused]] const auto n = ::write(2, kMsg, sizeof kMsg - 1);
      ::_exit(126);
    }
    ::execvp(argv[0], argv.data());
    static const char kMsg[] = "cannot start the program (is gnuplot installed? Debian: gnuplot-nox)\n";
    [[maybe_unused]] const auto n = ::write(2, kMsg, sizeof kMsg - 1);
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  GnuplotRun run;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], buffer, sizeof buffer);
    if (n > 0) {
      run.err.append(buffer, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fd[0]);
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
  return run;
}

std::string PngTerminal() {
  const GnuplotRun probe = RunGnuplot(".", {"-e", "set terminal pngcairo"});
  if (probe.status == 0) return "pngcairo";
  if (probe.status == 126 || probe.status == 127) {
    throw RunError(GnuplotProgram() + ": " + OneLine(probe.err));
  }
  return "png";  // a gnuplot built without cairo still has libgd's png
}

void RenderScript(const std::filesystem::path& dir, const std::string& script,
                  const std::vector<std::string>& pre) {
  std::vector<std::string> args;
  for (const auto& command : pre) {
    args.push_back("-e");
    args.push_back(command);
  }
  args.push_back(script);
  const GnuplotRun run = RunGnuplot(dir, args);
  if (run.status != 0) {
    throw RunError(script + ": " + GnuplotProgram() + " failed (exit status " +
                   std::to_string(run.status) + "): " +
                   (run.err.empty() ? "no message" : OneLine(run.err)));
  }
}

std::string GnuplotQuote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    out += c == '\n' ? ' ' : c;
  }
  return out + "'";
}

std::string OneLine(const std::string& text, size_t max_chars) {
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    // gnuplot points at the error with a caret line; it carries no words.
    const bool blank = line.find_first_not_of(" \t\r^") == std::string::npos;
    if (!blank) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      const size_t first = line.find_first_not_of(" \t");
      out += (out.empty() ? "" : " | ") + line.substr(first);
    }
    start = end + 1;
  }
  if (out.size() > max_chars) out = out.substr(0, max_chars - 3) + "...";
  return out;
}

}  // namespace koopctl::report
