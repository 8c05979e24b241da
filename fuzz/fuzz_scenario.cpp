// libFuzzer target: scenario files (srw-scenario/1, control/) with the robot,
// trajectory and gains files they name, and their `tuning:` section.
#include "control/scenario.hpp"
#include "control/tuning/tuning_settings.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] {
    const LoadedScenario loaded = loadScenarioFile(file);
    loadScenarioTuningSection(loaded.model, file);
  });
}
