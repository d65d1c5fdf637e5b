#include "koopctl/app/schema.hpp"

#include "koopctl/control/collect_spec.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/tune/cost.hpp"
#include "koopctl/tune/scenarios.hpp"
#include "koopctl/tune/tuner.hpp"

namespace koopctl::app {

std::vector<std::string> SchemaKinds() { return {"problem", "collect", "tuning"}; }

Json Schema(const std::string& kind) {
  if (kind == "problem") {
    // io::ProblemFile keeps the blocks of later modules raw (io comes before tune); their
    // declarations are filled in here.
    Json root = schema::ObjectSchema<io::ProblemFile>();
    const auto fill = [&](const char* key, Json declared) {
      Json& property = root["properties"][key];
      declared["description"] = property["description"];
      property = std::move(declared);
    };
    fill("cost", schema::ObjectSchema<tune::CostOptions>());
    fill("tuning", tune::TuningSchema());
    fill("scenarios", tune::ScenariosSchema());
    return schema::Document("koopctl problem file",
                            "A problem for koopctl simulate, collect, tune and reproduce (DESIGN.md).", root);
  }
  if (kind == "collect") {
    return schema::Document("koopctl collect block",
                            "The `collect` block of a problem file (koopctl collect, inline KFOSMC recipes).",
                            schema::ObjectSchema<control::CollectSpec>());
  }
  if (kind == "tuning") {
    return schema::Document("koopctl tuning block",
                            "The `tuning` block of a problem file (koopctl tune): one block, or blocks by controller.",
                            tune::TuningSchema());
  }
  const std::string near = NearestWord(kind, SchemaKinds());
  KOOPCTL_THROW("schema " << kind << ": expected " << schema::DescribeChoices(SchemaKinds())
                          << (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

}  // namespace koopctl::app
