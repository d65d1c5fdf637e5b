#pragma once
// Internal: one builder per dictionary type, each defined beside its implementation and listed
// once in the factory (src/koopman/dictionary.cpp). A builder validates the spec (unknown keys,
// bad values) and, where the spec lacks fitted values, fits them from context.data.

#include <memory>

#include "koopctl/koopman/dictionary.hpp"
#include "../json_util.hpp"

namespace koopctl::koopman::internal {

using Builder = std::unique_ptr<Dictionary> (*)(const nlohmann::json& spec, const DictionaryContext& context);

std::unique_ptr<Dictionary> BuildIdentity(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildConstant(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildMonomials(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildHermite(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildRbf(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildTrig(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildDelay(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildInputProduct(const nlohmann::json&, const DictionaryContext&);
std::unique_ptr<Dictionary> BuildConcatenation(const nlohmann::json&, const DictionaryContext&);

/// Builds a concatenation from a list of specs (where = "<source>: dictionary").
std::unique_ptr<class ConcatenatedDictionary> BuildList(const nlohmann::json& list, const DictionaryContext& context);

/// Resolves a state reference (a name from context.state_names or an index) for messages at `where`.
int ResolveState(const nlohmann::json& ref, const DictionaryContext& context, const std::string& where);

/// All samples of all episodes stacked (rows), for fitting scalings and centers. Throws InputError
/// naming `where` if there is no data (a saved spec must carry its fitted values).
MatrixX StackedData(const DictionaryContext& context, const std::string& where, const std::string& what);

}  // namespace koopctl::koopman::internal
