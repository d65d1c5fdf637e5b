#pragma once
// `koopctl schema KIND`: the JSON Schema (draft 2020-12) of an input kind, generated from the same
// declarations (Serialize, core/schema.hpp) that read and validate the files, so that an editor
// can check and complete them. The committed copies are schemas/KIND.schema.json.

#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::app {

/// The kinds that have a schema, in the order `koopctl schema --help` lists them.
std::vector<std::string> SchemaKinds();

/// The schema document of `kind`. Throws InputError naming the kind (with the nearest valid one).
Json Schema(const std::string& kind);

/// The key reference of `kind` in Markdown, made from Schema(kind): one table row per key (its
/// dotted path, what it may be, its default, its doc). The committed copies are schemas/KIND.md.
std::string SchemaMarkdown(const std::string& kind);

}  // namespace koopctl::app
