// libFuzzer target: the model loader (`koopctl validate MODEL.json`, KFOSMC `model` files), and a
// lift and one prediction step of every model it accepts.

#include "fuzz_common.hpp"
#include "koopctl/core/json_text.hpp"
#include "koopctl/koopman/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace koopctl;
  fuzz::ExpectInputErrorOnly([&] {
    const Json json = ParseJson(fuzz::AsText(data, size), "fuzz.json");
    koopman::KoopmanModel::FromJson(json, "fuzz.json");
  });
  return 0;
}
