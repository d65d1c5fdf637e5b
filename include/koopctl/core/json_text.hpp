#pragma once
// Parsing JSON text from users (files, `--set` values) into koopctl's Json with errors that name
// the source and the line and column. nlohmann-json does the parsing; this adds two guards it
// leaves to the caller:
//  - nesting: a value nested deeper than kMaxJsonDepth is refused by a scan of the brackets
//    *before* parsing. No koopctl input needs more than about ten levels, and code that walks a
//    document recursively (copies, dump(), destruction) would exhaust the stack on deep input.
//  - numbers that overflow a double (1e400): nlohmann reports them as out_of_range without a
//    position; here they are an InputError with the line and column, like a syntax error.
// ReadJsonFile (core/config.hpp) reads a file and calls ParseJson.

#include <string>
#include <string_view>

#include "koopctl/core/config.hpp"

namespace koopctl {

/// Deepest array/object nesting accepted in any koopctl JSON input.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text`; throws InputError "source: ..." for nesting beyond kMaxJsonDepth, malformed
/// JSON, or a number that overflows a double.
Json ParseJson(std::string_view text, const std::string& source);

}  // namespace koopctl
