#include "koopctl/app/compare.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <variant>

#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;

std::set<fs::path> FilesUnder(const fs::path& root) {
  std::set<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), root));
  return files;
}

std::string ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  KOOPCTL_THROW_UNLESS(in.good(), file.string() << ": cannot read it");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string Number(double v) { return FormatDouble(v); }

// Compares numbers, and keeps the largest relative difference of those that differ.
class NumberCheck {
 public:
  NumberCheck(const Tolerance& t, TreeComparison* c) : t_(t), c_(c) {}

  /// False when a and b differ beyond tolerance.
  bool Agree(double a, double b, const std::string& where) {
    if (a == b || (std::isnan(a) && std::isnan(b))) return true;
    const double scale = std::max(std::abs(a), std::abs(b));
    const double relative = std::abs(a - b) / scale;
    if (!(relative <= c_->max_relative)) c_->max_relative = relative, c_->max_relative_where = where;
    return std::abs(a - b) <= t_.atol + t_.rtol * scale;
  }

 private:
  Tolerance t_;
  TreeComparison* c_;
};

// A line of text as the text between its numbers and the numbers. A number starts at a digit, or
// at a sign or point before one, that does not continue a word ("dq1", "fig3" stay text).
using Token = std::variant<std::string, double>;

std::vector<Token> Tokens(std::string_view line) {
  std::vector<Token> tokens;
  std::string text;
  size_t i = 0;
  while (i < line.size()) {
    const bool after_word = i > 0 && (std::isalnum(static_cast<unsigned char>(line[i - 1])) || line[i - 1] == '_');
    size_t j = i;
    if (!after_word && (line[j] == '-' || line[j] == '+')) ++j;
    const bool starts = !after_word && j < line.size() &&
                        (std::isdigit(static_cast<unsigned char>(line[j])) ||
                         (line[j] == '.' && j + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[j + 1]))));
    double value = 0;
    const auto [end, ec] = starts ? std::from_chars(line.data() + j, line.data() + line.size(), value)
                                  : std::from_chars_result{line.data() + i, std::errc::invalid_argument};
    if (ec != std::errc{}) {
      text += line[i++];
      continue;
    }
    if (!text.empty()) tokens.emplace_back(std::move(text)), text.clear();
    tokens.emplace_back(line[i] == '-' ? -value : value);
    i = static_cast<size_t>(end - line.data());
  }
  if (!text.empty()) tokens.emplace_back(std::move(text));
  return tokens;
}

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  for (size_t start = 0; start < text.size();) {
    const size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// "" when the texts agree, else where and how they first differ.
std::string CompareText(std::string_view ref, std::string_view got, const std::string& file, NumberCheck* check) {
  const auto a = Lines(ref), b = Lines(got);
  if (a.size() != b.size()) return std::to_string(b.size()) + " lines, the reference has " + std::to_string(a.size());
  for (size_t l = 0; l < a.size(); ++l) {
    if (a[l] == b[l]) continue;
    const std::string where = "line " + std::to_string(l + 1);
    const auto ta = Tokens(a[l]), tb = Tokens(b[l]);
    bool same_shape = ta.size() == tb.size();
    for (size_t k = 0; same_shape && k < ta.size(); ++k) {
      same_shape = ta[k].index() == tb[k].index() && (ta[k].index() == 1 || ta[k] == tb[k]);
    }
    if (!same_shape) return where + ": '" + Echo(b[l]) + "', the reference has '" + Echo(a[l]) + "'";
    for (size_t k = 0; k < ta.size(); ++k) {
      if (ta[k].index() != 1) continue;
      const double x = std::get<double>(ta[k]), y = std::get<double>(tb[k]);
      if (!check->Agree(x, y, file + ": " + where)) {
        return where + ": " + Number(y) + ", the reference has " + Number(x);
      }
    }
  }
  return "";
}

// A relative path string in each tree that names the same file from each tree's folder.
bool SamePath(const std::string& a, const std::string& b, const fs::path& dir_a, const fs::path& dir_b) {
  if (a.empty() || b.empty() || fs::path(a).is_absolute() || fs::path(b).is_absolute()) return false;
  std::error_code ea, eb;
  const fs::path pa = fs::weakly_canonical(dir_a / a, ea), pb = fs::weakly_canonical(dir_b / b, eb);
  return !ea && !eb && fs::exists(pa) && pa == pb;
}

struct JsonWalk {
  fs::path dir_ref, dir_got;
  std::string file;
  NumberCheck* check;

  // "" when they agree, else the JSON pointer and what differs.
  std::string Compare(const Json& a, const Json& b, const std::string& where) const {
    const std::string at = where.empty() ? "/" : where;
    if (a.is_number() && b.is_number()) {
      const double x = a.get<double>(), y = b.get<double>();
      return check->Agree(x, y, file + ": " + at) ? "" : at + ": " + Number(y) + ", the reference has " + Number(x);
    }
    if (a.type() != b.type()) return at + ": a " + b.type_name() + ", the reference has a " + a.type_name();
    if (a.is_object()) {
      for (const auto& [key, value] : a.items()) {
        if (!b.contains(key)) return at + ": no key '" + Echo(key) + "', which the reference has";
        if (std::string d = Compare(value, b[key], where + "/" + key); !d.empty()) return d;
      }
      for (const auto& [key, value] : b.items())
        if (!a.contains(key)) return at + ": key '" + Echo(key) + "', which the reference does not have";
      return "";
    }
    if (a.is_array()) {
      if (a.size() != b.size())
        return at + ": " + std::to_string(b.size()) + " entries, the reference has " + std::to_string(a.size());
      for (size_t i = 0; i < a.size(); ++i)
        if (std::string d = Compare(a[i], b[i], where + "/" + std::to_string(i)); !d.empty()) return d;
      return "";
    }
    if (a == b || (a.is_string() && SamePath(a.get<std::string>(), b.get<std::string>(), dir_ref, dir_got))) return "";
    return at + ": " + Echo(b.dump()) + ", the reference has " + Echo(a.dump());
  }
};

}  // namespace

TreeComparison CompareTrees(const fs::path& reference, const fs::path& regenerated, const Tolerance& tolerance) {
  for (const fs::path& dir : {reference, regenerated})
    KOOPCTL_THROW_UNLESS(fs::is_directory(dir), dir.string() << ": expected a folder of reproduction outputs");
  TreeComparison c;
  const std::set<fs::path> ref = FilesUnder(reference), got = FilesUnder(regenerated);
  for (const fs::path& f : ref)
    if (!got.count(f)) c.differences.push_back(f.string() + ": missing (the reference has it)");
  for (const fs::path& f : got)
    if (!ref.count(f)) c.differences.push_back(f.string() + ": not in the reference");
  for (const fs::path& f : ref) {
    if (!got.count(f)) continue;
    if (f.extension() == ".png") {
      ++c.not_compared;
      continue;
    }
    const std::string a = ReadBytes(reference / f), b = ReadBytes(regenerated / f);
    if (a == b) {
      ++c.identical;
      continue;
    }
    NumberCheck check(tolerance, &c);
    std::string difference;
    if (f.extension() == ".json") {
      Json ja, jb;
      try {
        ja = Json::parse(a), jb = Json::parse(b);
      } catch (const Json::parse_error& e) {
        difference = std::string("not JSON: ") + e.what();
      }
      if (difference.empty())
        difference = JsonWalk{(reference / f).parent_path(), (regenerated / f).parent_path(), f.string(), &check}
                         .Compare(ja, jb, "");
    } else {
      difference = CompareText(a, b, f.string(), &check);
    }
    if (!difference.empty()) c.differences.push_back(f.string() + ": " + difference);
    else ++c.within_tolerance;
  }
  return c;
}

std::string Summary(const TreeComparison& c, const Tolerance& tolerance) {
  std::ostringstream s;
  s << c.identical + c.within_tolerance + c.not_compared + static_cast<long>(c.differences.size()) << " files: "
    << c.identical << " identical, " << c.within_tolerance << " within tolerance (rtol " << Number(tolerance.rtol)
    << ", atol " << Number(tolerance.atol) << "), " << c.not_compared << " figures not compared; "
    << c.differences.size() << " differ";
  if (c.max_relative > 0) s << "; largest relative difference " << Number(c.max_relative) << " at " << c.max_relative_where;
  return s.str();
}

}  // namespace koopctl::app
