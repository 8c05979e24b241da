// libFuzzer target: state files (srw-state/1) of the reference robot.
#include "core/state_file.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] { loadStateFile(fuzz::referenceRobot(), file); });
}
