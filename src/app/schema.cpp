#include "koopctl/app/schema.hpp"

#include "koopctl/control/collect_spec.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/tune/cost.hpp"

namespace koopctl::app {

std::vector<std::string> SchemaKinds() { return {"problem", "collect"}; }

Json Schema(const std::string& kind) {
  if (kind == "problem") {
    // io::ProblemFile keeps the blocks of later modules raw (io comes before tune); their
    // declarations are filled in here.
    Json root = schema::ObjectSchema<io::ProblemFile>();
    Json& cost = root["properties"]["cost"];
    const Json doc = cost["description"];
    cost = schema::ObjectSchema<tune::CostOptions>();
    cost["description"] = doc;
    return schema::Document("koopctl problem file",
                            "A problem for koopctl simulate, collect, tune and reproduce (DESIGN.md).", root);
  }
  if (kind == "collect") {
    return schema::Document("koopctl collect block",
                            "The `collect` block of a problem file (koopctl collect, inline KFOSMC recipes).",
                            schema::ObjectSchema<control::CollectSpec>());
  }
  const std::string near = NearestWord(kind, SchemaKinds());
  KOOPCTL_THROW("schema " << kind << ": expected " << schema::DescribeChoices(SchemaKinds())
                          << (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

}  // namespace koopctl::app
