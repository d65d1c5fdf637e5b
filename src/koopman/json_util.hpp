#pragma once
// Internal helpers for the koopman module's JSON: key checks that suggest the nearest valid key,
// typed getters whose errors name the source, the key path and the bad value, and matrices as
// arrays of rows. Not part of the public API.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "koopctl/core/types.hpp"

namespace koopctl::koopman::internal {

/// Throws InputError unless `object` is a JSON object whose keys are all in `allowed`; an unknown
/// key is reported with the nearest allowed key. `where` is "<source>: <key path>".
void CheckKeys(const nlohmann::json& object, const std::vector<std::string>& allowed,
               const std::string& where);

/// "where.key" for messages ("where" already carries the source).
std::string Join(const std::string& where, const std::string& key);

double GetNumber(const nlohmann::json& object, const std::string& key, const std::string& where);
int GetInt(const nlohmann::json& object, const std::string& key, const std::string& where);
std::string GetString(const nlohmann::json& object, const std::string& key, const std::string& where);
std::vector<std::string> GetStringList(const nlohmann::json& object, const std::string& key,
                                       const std::string& where);

/// Matrices are stored as arrays of rows; an r x 0 matrix is an array of r empty rows and a
/// 0-row matrix is [] (its column count then comes from `cols_if_empty`).
nlohmann::json MatrixToJson(const MatrixX& m);
MatrixX MatrixFromJson(const nlohmann::json& j, const std::string& where, long cols_if_empty = 0);
nlohmann::json VectorToJson(const VectorX& v);
VectorX VectorFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace koopctl::koopman::internal
