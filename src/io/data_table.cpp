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

size_t Elements(const matvar_t& v) {
  size_t n = 1;
  for (int d = 0; d < v.rank; ++d) n *= v.dims[d];
  return n;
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
    KOOPCTL_THROW_UNLESS(IsNumericClass(v.class_type) && !v.isComplex && v.data != nullptr,
                         source_ << ": variable " << where << ": expected a real numeric array, got "
                                 << (v.isComplex ? "a complex one" : "class " + ClassName(v.class_type)));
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
      KOOPCTL_THROW_UNLESS(cell && cell->class_type == MAT_C_CHAR && cell->data,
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

  // A char array's text; MATLAB and scipy store ASCII as 8- or 16-bit code units.
  static std::string Text(const matvar_t& c) {
    std::string out;
    const size_t n = Elements(c);
    for (size_t i = 0; i < n; ++i) {
      const unsigned code = c.data_size == 1 ? static_cast<const std::uint8_t*>(c.data)[i]
                                             : static_cast<const std::uint16_t*>(c.data)[i];
      out += static_cast<char>(code < 128 ? code : '?');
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

std::vector<std::pair<std::string, matvar_t*>> Fields(matvar_t& s, size_t index) {
  std::vector<std::pair<std::string, matvar_t*>> out;
  char* const* names = Mat_VarGetStructFieldnames(&s);
  for (unsigned f = 0; f < Mat_VarGetNumberOfFields(&s); ++f) {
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

CsvTable ReadMatTable(const std::filesystem::path& path) {
  const Reader reader(path.string());
  MatFile file(Mat_Open(path.string().c_str(), MAT_ACC_RDONLY));
  KOOPCTL_THROW_UNLESS(file != nullptr, path.string() << ": cannot open as a MATLAB file (version 5 or 7.3)");
  std::vector<MatVar> vars;
  while (MatVar info{Mat_VarReadNextInfo(file.get())}) {
    MatVar full{Mat_VarRead(file.get(), info->name)};
    KOOPCTL_THROW_UNLESS(full != nullptr, path.string() << ": variable " << info->name << ": cannot be read");
    vars.push_back(std::move(full));
  }
  KOOPCTL_THROW_UNLESS(!vars.empty(), path.string() << ": holds no variables");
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
      Append(reader, ReadGroup(reader, Fields(*v, i), where + "."), episode++, where, &table);
    }
  }
  return table;
}

CsvTable ReadDataTable(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mat" ? ReadMatTable(path) : ReadCsv(path);
}

}  // namespace koopctl::io
