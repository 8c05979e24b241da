// libFuzzer target: tuning files (srw-tuning/1, control/tuning/).
#include "control/tuning/tuning_settings.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] {
    const TuningSettings settings = loadTuningFile(fuzz::referenceRobot(), file);
    validateTuningSettings(fuzz::referenceRobot(), settings);
  });
}
