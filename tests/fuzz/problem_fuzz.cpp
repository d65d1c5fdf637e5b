// libFuzzer target: the problem loader (JSON text -> validated problem with its controllers built),
// as `koopctl simulate` reads a problem file. Relative paths resolve in problems/, so seeds from
// there find their model files.

#include "fuzz_common.hpp"
#include "koopctl/core/json_text.hpp"
#include "koopctl/io/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace koopctl;
  fuzz::ExpectInputErrorOnly([&] {
    Json json = ParseJson(fuzz::AsText(data, size), "fuzz.json");
    // Inline model recipes would run collect and identify (seconds per input): refused here, so
    // the target stays at loader speed; their blocks are fuzzed by the other targets.
    io::LoadProblemJson(std::move(json), KOOPCTL_SOURCE_DIR "/problems/fuzz.json", io::LoadOptions{});
  });
  return 0;
}
