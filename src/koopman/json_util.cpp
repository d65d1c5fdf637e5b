#include "json_util.hpp"

#include <algorithm>
#include <cmath>

#include "koopctl/core/config.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {

void CheckKeys(const nlohmann::json& object, const std::vector<std::string>& allowed,
               const std::string& where) {
  std::string at = where;
  while (!at.empty() && (at.back() == ' ' || at.back() == ':')) at.pop_back();
  KOOPCTL_THROW_UNLESS(object.is_object(), at << ": expected an object, got " << object.dump().substr(0, 80));
  for (const auto& item : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
    const std::string best = NearestWord(item.key(), allowed);
    std::ostringstream msg;
    msg << Join(where, item.key()) << ": unknown key '" << item.key() << "'";
    if (!best.empty()) msg << " (did you mean '" << best << "'?)";
    throw InputError(msg.str());
  }
}

std::string Join(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  if (where.back() == ' ' || where.back() == ':') return where + key;
  return where + "." + key;
}

double GetNumber(const nlohmann::json& object, const std::string& key, const std::string& where) {
  KOOPCTL_THROW_UNLESS(object.contains(key), Join(where, key) << ": missing");
  const auto& v = object.at(key);
  KOOPCTL_THROW_UNLESS(v.is_number() && std::isfinite(v.get<double>()),
                       Join(where, key) << ": expected a finite number, got " << v.dump());
  return v.get<double>();
}

int GetInt(const nlohmann::json& object, const std::string& key, const std::string& where) {
  KOOPCTL_THROW_UNLESS(object.contains(key), Join(where, key) << ": missing");
  const auto& v = object.at(key);
  KOOPCTL_THROW_UNLESS(v.is_number_integer(),
                       Join(where, key) << ": expected an integer, got " << v.dump());
  return v.get<int>();
}

std::string GetString(const nlohmann::json& object, const std::string& key, const std::string& where) {
  KOOPCTL_THROW_UNLESS(object.contains(key), Join(where, key) << ": missing");
  const auto& v = object.at(key);
  KOOPCTL_THROW_UNLESS(v.is_string(), Join(where, key) << ": expected a string, got " << v.dump());
  return v.get<std::string>();
}

std::vector<std::string> GetStringList(const nlohmann::json& object, const std::string& key,
                                       const std::string& where) {
  KOOPCTL_THROW_UNLESS(object.contains(key), Join(where, key) << ": missing");
  const auto& v = object.at(key);
  KOOPCTL_THROW_UNLESS(v.is_array(), Join(where, key) << ": expected a list of names, got " << v.dump());
  std::vector<std::string> out;
  for (const auto& e : v) {
    KOOPCTL_THROW_UNLESS(e.is_string(), Join(where, key) << ": expected a list of names, got " << v.dump());
    out.push_back(e.get<std::string>());
  }
  return out;
}

nlohmann::json MatrixToJson(const MatrixX& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

MatrixX MatrixFromJson(const nlohmann::json& j, const std::string& where, long cols_if_empty) {
  KOOPCTL_THROW_UNLESS(j.is_array(), where << ": expected an array of rows, got " << j.dump().substr(0, 80));
  if (j.empty()) return MatrixX(0, cols_if_empty);
  const long cols = j[0].is_array() ? static_cast<long>(j[0].size()) : -1;
  MatrixX m(static_cast<long>(j.size()), std::max(cols, 0L));
  for (size_t r = 0; r < j.size(); ++r) {
    KOOPCTL_THROW_UNLESS(j[r].is_array() && static_cast<long>(j[r].size()) == cols,
                         where << ": row " << r << " expected " << cols << " numbers, got "
                               << j[r].dump().substr(0, 80));
    for (long c = 0; c < cols; ++c) {
      const auto& v = j[r][c];
      KOOPCTL_THROW_UNLESS(v.is_number(), where << ": row " << r << " column " << c
                                                << ": expected a number, got " << v.dump());
      m(static_cast<long>(r), c) = v.get<double>();
    }
  }
  return m;
}

nlohmann::json VectorToJson(const VectorX& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

VectorX VectorFromJson(const nlohmann::json& j, const std::string& where) {
  KOOPCTL_THROW_UNLESS(j.is_array(), where << ": expected an array of numbers, got " << j.dump());
  VectorX v(static_cast<long>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) {
    KOOPCTL_THROW_UNLESS(j[i].is_number() && std::isfinite(j[i].get<double>()),
                         where << "[" << i << "]: expected a finite number, got " << j[i].dump());
    v[static_cast<long>(i)] = j[i].get<double>();
  }
  return v;
}

}  // namespace koopctl::koopman::internal
