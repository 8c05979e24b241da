// libFuzzer target: capture target files (srw-target/1 with mass and handles, planning/).
#include "planning/capture_target.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] { loadCaptureTarget(fuzz::referenceRobot(), file); });
}
