#include "koopctl/core/schema_eigen.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::schema {

MatrixX MatrixFromJson(const Json& rows, const std::string& where) {
  KOOPCTL_THROW_UNLESS(rows.is_array(), where << ": expected an array of rows, got " << rows.dump().substr(0, 80));
  if (rows.empty()) return MatrixX(0, 0);
  const Json& first = rows[0];
  KOOPCTL_THROW_UNLESS(first.is_array(), where << "[0]: expected an array of numbers (a row), got "
                                                << first.dump().substr(0, 80));
  const auto cols = static_cast<Eigen::Index>(first.size());
  MatrixX m(static_cast<Eigen::Index>(rows.size()), cols);
  for (size_t r = 0; r < rows.size(); ++r) {
    const Json& row = rows[r];
    KOOPCTL_THROW_UNLESS(row.is_array() && static_cast<Eigen::Index>(row.size()) == cols,
                         where << "[" << r << "]: expected a row of " << cols << " numbers (as row 0), got "
                               << row.dump().substr(0, 80));
    for (Eigen::Index c = 0; c < cols; ++c) {
      const Json& v = row[static_cast<size_t>(c)];
      KOOPCTL_THROW_UNLESS(v.is_number() && std::isfinite(v.get<double>()),
                           where << "[" << r << "][" << c << "]: expected a finite number, got " << v.dump());
      m(static_cast<Eigen::Index>(r), c) = v.get<double>();
    }
  }
  return m;
}

Json MatrixToJson(const MatrixX& m) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json VectorToJson(const VectorX& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

Json MatrixSchema() {
  return {{"type", "array"}, {"items", {{"type", "array"}, {"items", {{"type", "number"}}}}}};
}

void Matrix::ReadFrom(ConfigNode& node, const std::string& key, Matrix* value) {
  value->value = MatrixFromJson(node.Raw(key), node.Where(key));
}

}  // namespace koopctl::schema
