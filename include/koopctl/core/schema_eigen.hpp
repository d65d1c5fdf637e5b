#pragma once
// Matrices in input files, as arrays of rows (the model file's A, B, C; RBF centers), for the
// schema declarations (core/schema.hpp): a Custom field type, and the functions it is made of.
// An entry that is not a finite number is reported at its place, "FILE: A[2][3]: expected a
// finite number, got \"x\"", and a ragged row at its row.

#include <string>

#include "koopctl/core/config.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::schema {

/// [] is a 0 x 0 matrix; r x 0 is r empty rows. `where` is "FILE: key.path".
MatrixX MatrixFromJson(const Json& rows, const std::string& where);
Json MatrixToJson(const MatrixX& m);
Json VectorToJson(const VectorX& v);
/// {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}.
Json MatrixSchema();

/// A required matrix field: Nvp("A", &a, "...").Required() (the key must be present).
struct Matrix {
  MatrixX value;
  static void ReadFrom(ConfigNode& node, const std::string& key, Matrix* value);
  static Json ToJson(const Matrix& value) { return MatrixToJson(value.value); }
  static Json JsonSchema() { return MatrixSchema(); }
};

}  // namespace koopctl::schema
