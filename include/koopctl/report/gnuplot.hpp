#pragma once
// Running the real gnuplot on a script file. koopctl draws nothing itself: it writes gnuplot
// scripts that a user can read, edit and re-run, and runs gnuplot on them as a subprocess.
//
// The program is `gnuplot` from PATH, or $KOOPCTL_GNUPLOT when set (so that a test, or a user
// with gnuplot elsewhere, can choose it). Failures are RunError (exit 1): the input was fine but
// the figure could not be made.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace koopctl::report {

struct GnuplotRun {
  int status = -1;  ///< the exit status; 127 if the program could not be started
  std::string err;  ///< what gnuplot wrote to stderr
};

/// $KOOPCTL_GNUPLOT if set and non-empty, else "gnuplot".
std::string GnuplotProgram();

/// Runs `GnuplotProgram() args...` with working directory `dir`, stdin and stdout on /dev/null,
/// and captures stderr. Never throws for a failing gnuplot; the caller reads the status.
GnuplotRun RunGnuplot(const std::filesystem::path& dir, const std::vector<std::string>& args);

/// "pngcairo" when this gnuplot has it (anti-aliased, UTF-8 labels), else "png". Throws RunError
/// when gnuplot cannot be run at all.
std::string PngTerminal();

/// Runs gnuplot on `script` (a file name inside `dir`) from `dir`; `pre` are commands run before
/// the script (gnuplot -e). Throws RunError naming the script, with gnuplot's stderr in one line.
void RenderScript(const std::filesystem::path& dir, const std::string& script,
                  const std::vector<std::string>& pre = {});

/// A gnuplot string literal: single quotes, which take no backslash escapes; ' is written ''.
std::string GnuplotQuote(std::string_view text);

/// Non-empty lines of `text` joined by " | ", cut to `max_chars` (one-line error messages).
std::string OneLine(const std::string& text, size_t max_chars = 300);

}  // namespace koopctl::report
