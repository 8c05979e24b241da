// libFuzzer target: gains files (srw-gains/1, control/).
#include "control/scenario.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] { loadGainsFile(fuzz::referenceRobot(), file); });
}
