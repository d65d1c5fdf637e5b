#pragma once
// Internal: one builder per dictionary type, each defined beside its implementation and chosen by
// the spec's alternative (DictionaryVariant is the registry; MakeDictionary visits it). The spec
// is already read and range-checked; a builder checks what needs the context (state names,
// sizes, data) and, where the spec lacks fitted values, fits them from context.data.

#include <memory>

#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman::internal {

std::unique_ptr<Dictionary> Build(const IdentitySpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const ConstantSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const MonomialsSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const HermiteSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const RbfSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const TrigSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const DelaySpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const InputProductSpec&, const DictionaryContext&);
std::unique_ptr<Dictionary> Build(const ConcatenationSpec&, const DictionaryContext&);

/// Builds a concatenation from a list of specs (context.where names the list).
std::unique_ptr<class ConcatenatedDictionary> BuildList(const DictionaryList& list, const DictionaryContext& context);

/// "where.key" for messages (`where` already carries the source).
inline std::string Join(const std::string& where, const std::string& key) { return where + "." + key; }

/// Resolves a state reference (a name from context.state_names or an index) for messages at `where`.
int ResolveState(const Json& ref, const DictionaryContext& context, const std::string& where);

/// All samples of all episodes stacked (rows), for fitting scalings and centers. Throws InputError
/// naming `where` if there is no data (a saved spec must carry its fitted values).
MatrixX StackedData(const DictionaryContext& context, const std::string& where, const std::string& what);

}  // namespace koopctl::koopman::internal
