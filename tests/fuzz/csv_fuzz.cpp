// libFuzzer target: the CSV readers (core ReadCsv and the trajectory reader behind identify and
// validate) on arbitrary bytes.

#include "fuzz_common.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/io/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace koopctl;
  const fuzz::MemoryFile file(data, size);
  fuzz::ExpectInputErrorOnly([&] { ReadCsv(file.path()); });
  fuzz::ExpectInputErrorOnly([&] {
    io::ReadTrajectories({file.path()}, {"q1", "q2", "dq1", "dq2"}, {"tau1", "tau2"});
  });
  return 0;
}
