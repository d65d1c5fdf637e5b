// libFuzzer target: the identification config reader (`koopctl identify --config`).

#include "fuzz_common.hpp"
#include "koopctl/core/json_text.hpp"
#include "koopctl/koopman/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace koopctl;
  fuzz::ExpectInputErrorOnly([&] {
    const Json json = ParseJson(fuzz::AsText(data, size), "fuzz.json");
    koopman::IdentifyConfig::FromJson(json, "fuzz.json");
  });
  return 0;
}
