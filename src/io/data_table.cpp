#include "koopctl/io/data_table.hpp"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "koopctl/core/error.hpp"
#include "koopctl/core/input_file.hpp"
#include "koopctl/core/resources.hpp"
#include "mat5_check.hpp"

namespace koopctl::io {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

std::string Shape(const matvar_t& v) {
  std::ostringstream s;
  for (int d = 0; d < v.rank; ++d) s << (d ? "x" : "") << v.dims[d];
  return s.str();
}

// Far above any file, low enough that counts times 8 never overflow.
constexpr size_t kMaxElements = size_t{1} << 48;

/// The product of the dimensions; kMaxElements + 1 for a product beyond kMaxElements.
size_t Elements(const matvar_t& v) {
  size_t n = 1;
  for (int d = 0; d < v.rank; ++d) {
    if (v.dims[d] != 0 && n > kMaxElements / v.dims[d]) return kMaxElements + 1;
    n *= v.dims[d];
  }
  return n;
}

/// Holds the values its dimensions say (matio sets nbytes to what it read).
bool HoldsItsElements(const matvar_t& v) {
  return v.data != nullptr && v.data_size > 0 && v.nbytes / static_cast<size_t>(v.data_size) >= Elements(v);
}

/// A variable's name as it may appear in a message: matio gives null for an unnamed one, and a
/// version 7.3 file may name a dataset anything.
std::string NameOf(const char* name, size_t index) {
  if (name && internal::IsMatName(name)) return name;
  std::string out = "#";  // appended: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string
  out += std::to_string(index);
  return out;
}

bool IsNumericClass(matio_classes c) { return c >= MAT_C_DOUBLE && c <= MAT_C_UINT64; }

std::string ClassName(matio_classes c) {
  static const char* const kNames[] = {"empty", "cell",  "struct", "object", "char",   "sparse",
                                       "double", "single", "int8", "uint8",  "int16",  "uint16",
                                       "int32", "uint32", "int64", "uint64", "function", "opaque"};
  const auto i = static_cast<size_t>(c);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

// Element i of a real numeric variable, as a double (matio keeps each class's own type).
double ElementAsDouble(const matvar_t& v, size_t i) {
  switch (v.data_type) {
    case MAT_T_DOUBLE: return static_cast<const double*>(v.data)[i];
    case MAT_T_SINGLE: return static_cast<const float*>(v.data)[i];
    case MAT_T_INT8: return static_cast<const std::int8_t*>(v.data)[i];
    case MAT_T_UINT8: return static_cast<const std::uint8_t*>(v.data)[i];
    case MAT_T_INT16: return static_cast<const std::int16_t*>(v.data)[i];
    case MAT_T_UINT16: return static_cast<const std::uint16_t*>(v.data)[i];
    case MAT_T_INT32: return static_cast<const std::int32_t*>(v.data)[i];
    case MAT_T_UINT32: return static_cast<const std::uint32_t*>(v.data)[i];
    case MAT_T_INT64: return static_cast<double>(static_cast<const std::int64_t*>(v.data)[i]);
    case MAT_T_UINT64: return static_cast<double>(static_cast<const std::uint64_t*>(v.data)[i]);
    default: KOOPCTL_DEMAND(false); return 0;
  }
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  // `where` names the variable ("q1", "runs(2).q1") in messages.
  void CheckNumeric(const matvar_t& v, const std::string& where) const {
    KOOPCTL_THROW_UNLESS(IsNumericClass(v.class_type) && !v.isComplex,
                         source_ << ": variable " << where << ": expected a real numeric array, got "
                                 << (v.isComplex ? "a complex one" : "class " + ClassName(v.class_type)));
    KOOPCTL_THROW_UNLESS(Elements(v) == 0 || HoldsItsElements(v),
                         source_ << ": variable " << where << ": holds fewer values than its dimensions "
                                 << Shape(v) << " say");
  }

  std::vector<double> Vector(const matvar_t& v, const std::string& where) const {
    CheckNumeric(v, where);
    KOOPCTL_THROW_UNLESS(v.rank == 2 && (v.dims[0] == 1 || v.dims[1] == 1),
                         source_ << ": variable " << where << ": expected a vector (one column), got a "
                                 << Shape(v) << " array");
    std::vector<double> out(Elements(v));
    for (size_t i = 0; i < out.size(); ++i) out[i] = Finite(ElementAsDouble(v, i), where, i);
    return out;
  }

  // Columns of a rows-are-samples matrix (MATLAB stores it column-major).
  std::vector<std::vector<double>> Columns(const matvar_t& v, size_t count, const std::string& where) const {
    CheckNumeric(v, where);
    KOOPCTL_THROW_UNLESS(v.rank == 2 && v.dims[1] == count,
                         source_ << ": variable " << where << ": expected a matrix with " << count
                                 << " columns (one per entry of names), got a " << Shape(v) << " array");
    std::vector<std::vector<double>> out(count, std::vector<double>(v.dims[0]));
    for (size_t c = 0; c < count; ++c) {
      for (size_t r = 0; r < v.dims[0]; ++r) {
        out[c][r] = Finite(ElementAsDouble(v, r + c * v.dims[0]), where, r + c * v.dims[0]);
      }
    }
    return out;
  }

  std::vector<std::string> Names(matvar_t& v, const std::string& where) const {
    KOOPCTL_THROW_UNLESS(v.class_type == MAT_C_CELL, source_ << ": variable " << where
                                                             << ": expected a cell array of strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < Elements(v); ++i) {
      const matvar_t* cell = Mat_VarGetCell(&v, static_cast<int>(i));
      KOOPCTL_THROW_UNLESS(cell && cell->class_type == MAT_C_CHAR && HoldsItsElements(*cell) &&
                               (cell->data_size == 1 || cell->data_size == 2 || cell->data_size == 4),
                           source_ << ": variable " << where << "{" << i + 1 << "}: expected a string");
      out.push_back(Text(*cell));
    }
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  double Finite(double value, const std::string& where, size_t index) const {
    KOOPCTL_THROW_UNLESS(std::isfinite(value), source_ << ": variable " << where << ", element " << index + 1
                                                       << ": expected a finite number, got " << value);
    return value;
  }

  // A char array's text; MATLAB and scipy store ASCII as 8- or 16-bit code units. A name
  // longer than any column name is cut (it only has to fail to match, and appear in a message).
  static std::string Text(const matvar_t& c) {
    std::string out;
    const size_t n = std::min<size_t>(Elements(c), 256);
    for (size_t i = 0; i < n; ++i) {
      const std::uint32_t code = c.data_size == 1   ? static_cast<const std::uint8_t*>(c.data)[i]
                                 : c.data_size == 2 ? static_cast<const std::uint16_t*>(c.data)[i]
                                                    : static_cast<const std::uint32_t*>(c.data)[i];
      out += static_cast<char>(code >= 32 && code < 127 ? code : '?');
    }
    return out;
  }

  std::string source_;
};

// The columns of one group of variables (the whole file, or one struct): (name, values) pairs.
using Named = std::vector<std::pair<std::string, std::vector<double>>>;

// Reads a group given as (name, variable) pairs, in either the per-column or the data + names
// layout. `prefix` qualifies variable names in messages ("runs(2)." for a struct element).
Named ReadGroup(const Reader& reader, const std::vector<std::pair<std::string, matvar_t*>>& vars,
                const std::string& prefix) {
  matvar_t *data = nullptr, *names = nullptr;
  for (const auto& [name, v] : vars) {
    if (name == "data") data = v;
    if (name == "names") names = v;
  }
  Named out;
  if (names || data) {
    KOOPCTL_THROW_UNLESS(names && data, reader.source() << ": variable " << prefix << (names ? "names" : "data")
                                                        << ": expected both `data` (a matrix) and `names` "
                                                           "(a cell array of its column names)");
    const auto header = reader.Names(*names, prefix + "names");
    auto columns = reader.Columns(*data, header.size(), prefix + "data");
    for (size_t c = 0; c < header.size(); ++c) out.emplace_back(header[c], std::move(columns[c]));
  }
  for (const auto& [name, v] : vars) {
    KOOPCTL_THROW_UNLESS(v != nullptr, reader.source() << ": variable " << prefix << name << ": is empty");
    if (name == "data" || name == "names") continue;
    out.emplace_back(name, reader.Vector(*v, prefix + name));
  }
  return out;
}

std::vector<std::pair<std::string, matvar_t*>> Fields(const Reader& reader, matvar_t& s, size_t index,
                                                      const std::string& where) {
  std::vector<std::pair<std::string, matvar_t*>> out;
  char* const* names = Mat_VarGetStructFieldnames(&s);
  const unsigned count = Mat_VarGetNumberOfFields(&s);
  // matio leaves the field table null when it could not allocate or read it.
  KOOPCTL_THROW_UNLESS(count == 0 || (names && s.data && s.nbytes / sizeof(matvar_t*) / count >= Elements(s)),
                       reader.source() << ": variable " << where << ": holds fewer fields than it declares");
  for (unsigned f = 0; f < count; ++f) {
    KOOPCTL_THROW_UNLESS(names[f] && internal::IsMatName(names[f]),
                         reader.source() << ": variable " << where << ", field " << f + 1
                                         << ": its name is not a MATLAB identifier");
    out.emplace_back(names[f], Mat_VarGetStructFieldByIndex(&s, f, index));
  }
  return out;
}

// Appends one group's columns to the table, checking names and lengths; `episode` >= 0 adds the
// episode column for a struct group.
void Append(const Reader& reader, Named group, long episode, const std::string& where, CsvTable* table) {
  KOOPCTL_THROW_UNLESS(!group.empty(), reader.source() << ": variable " << where << ": has no columns");
  if (episode >= 0) {
    for (const auto& [name, values] : group) {
      KOOPCTL_THROW_UNLESS(name != "episode", reader.source() << ": variable " << where
                                                              << ".episode: a struct is one episode already; "
                                                                 "drop its episode field");
    }
    group.emplace_back("episode", std::vector<double>(group.front().second.size(), static_cast<double>(episode)));
  }
  std::vector<std::string> header;
  for (const auto& [name, values] : group) header.push_back(name);
  if (table->header.empty()) {
    table->header = header;
    table->columns.resize(header.size());
  }
  KOOPCTL_THROW_UNLESS(header == table->header, reader.source() << ": variable " << where
                                                                << ": its columns differ from the first episode's");
  const size_t rows = group.front().second.size();
  for (size_t c = 0; c < group.size(); ++c) {
    KOOPCTL_THROW_UNLESS(group[c].second.size() == rows,
                         reader.source() << ": variable " << (where.empty() ? "" : where + ".") << group[c].first
                                         << ": expected " << rows << " rows like " << group.front().first
                                         << ", got " << group[c].second.size());
    auto& column = table->columns[c];
    column.insert(column.end(), group[c].second.begin(), group[c].second.end());
  }
  for (size_t r = 0; r < rows; ++r) table->lines.push_back(static_cast<long>(table->lines.size()) + 1);
}

}  // namespace

namespace {

// matio's own log lines would add lines to koopctl's one-line errors (and its default handler
// aborts on an error); its failures surface as koopctl's refusals instead.
void SilenceMatio() {
  static const int once = Mat_LogInitFunc("koopctl", [](int, char*) {});
  (void)once;
}

// Deflate's largest expansion is about 1032:1, so no variable of a version 7.3 (HDF5) file can
// declare more data than this many times the file's size and still hold it.
constexpr double kMaxInflation = 1032;

// Checks the file before matio reads it; returns the bytes of data its variables declare
// (version 5; version 7.3 is checked per variable, from matio's info, before each is read).
double CheckBeforeReading(const std::filesystem::path& path, internal::MatVersion* version) {
  const std::string bytes = ReadInputFile(path);
  *version = internal::MatHeaderVersion(bytes);
  KOOPCTL_THROW_UNLESS(*version != internal::MatVersion::kUnknown,
                       path.string() << ": cannot open as a MATLAB file (version 5 or 7.3)");
  return *version == internal::MatVersion::kV5 ? internal::CheckMat5(bytes, path.string()) : 0;
}

// A version 7.3 variable's declared size, against the file's size and the memory budget.
void CheckDeclared(const matvar_t& info, const std::string& where, double file_bytes) {
  size_t count = Elements(info);
  if (info.class_type == MAT_C_STRUCT) count *= std::max(1u, Mat_VarGetNumberOfFields(const_cast<matvar_t*>(&info)));
  const double bytes = 8.0 * static_cast<double>(count);
  KOOPCTL_THROW_UNLESS(count <= kMaxElements && bytes <= kMaxInflation * file_bytes,
                       where << ": declares " << Shape(info) << " elements, more than a file of "
                             << FormatBytes(file_bytes) << " can hold");
  CheckMemory(3 * bytes, where, "its data");
}

std::vector<MatVar> ReadVariables(const std::filesystem::path& path) {
  internal::MatVersion version = internal::MatVersion::kUnknown;
  const double declared = CheckBeforeReading(path, &version);
  // matio's copy, koopctl's columns and the table they are appended to.
  CheckMemory(3 * declared, path.string(), "the variables' data");
  const double file_bytes = static_cast<double>(InputFileSize(path));
  SilenceMatio();
  MatFile file(Mat_Open(path.string().c_str(), MAT_ACC_RDONLY));
  KOOPCTL_THROW_UNLESS(file != nullptr, path.string() << ": cannot open as a MATLAB file (version 5 or 7.3)");
  std::vector<MatVar> vars;
  while (MatVar info{Mat_VarReadNextInfo(file.get())}) {
    const std::string where = path.string() + ": variable " + NameOf(info->name, vars.size() + 1);
    KOOPCTL_THROW_UNLESS(info->name && internal::IsMatName(info->name),
                         where << ": its name is not a MATLAB identifier");
    if (version == internal::MatVersion::kV73) CheckDeclared(*info, where, file_bytes);
    MatVar full{Mat_VarRead(file.get(), info->name)};
    KOOPCTL_THROW_UNLESS(full != nullptr && full->name, where << ": cannot be read");
    vars.push_back(std::move(full));
  }
  KOOPCTL_THROW_UNLESS(!vars.empty(), path.string() << ": holds no variables");
  return vars;
}

}  // namespace

CsvTable ReadMatTable(const std::filesystem::path& path) {
  const Reader reader(path.string());
  std::vector<MatVar> vars = ReadVariables(path);
  const bool structs = vars.front()->class_type == MAT_C_STRUCT;
  CsvTable table;
  table.source = path.string();
  if (!structs) {
    std::vector<std::pair<std::string, matvar_t*>> group;
    for (auto& v : vars) {
      KOOPCTL_THROW_UNLESS(v->class_type != MAT_C_STRUCT, path.string() << ": variable " << v->name
                                                                        << ": a struct beside plain columns; use "
                                                                           "one layout for the whole file");
      group.emplace_back(v->name, v.get());
    }
    Append(reader, ReadGroup(reader, group, ""), -1, "", &table);
    return table;
  }
  long episode = 0;
  for (auto& v : vars) {
    KOOPCTL_THROW_UNLESS(v->class_type == MAT_C_STRUCT, path.string() << ": variable " << v->name
                                                                      << ": expected a struct (one per episode) like "
                                                                      << vars.front()->name);
    const size_t count = Elements(*v);
    for (size_t i = 0; i < count; ++i) {
      const std::string where = count == 1 ? v->name : std::string(v->name) + "(" + std::to_string(i + 1) + ")";
      Append(reader, ReadGroup(reader, Fields(reader, *v, i, where), where + "."), episode++, where, &table);
    }
  }
  return table;
}

bool IsMatFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mat";
}

CsvTable ReadDataTable(const std::filesystem::path& path) { return IsMatFile(path) ? ReadMatTable(path) : ReadCsv(path); }

}  // namespace koopctl::io
