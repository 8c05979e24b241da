// Campaign throughput: samples per second of the short execute-only
// campaign (tests/data/campaign/short_execute.yaml: 1 s of the paper's
// manoeuvre on the full plant with the sensor and actuator errors, 6
// samples) against the worker threads. The MPI ranks' figures come from
// bench/campaign_mpi.sh (a launcher cannot run inside a benchmark loop).
#include <benchmark/benchmark.h>

#include "campaign/campaign_run.hpp"

namespace {

const srw::Campaign& campaign() {
  static const srw::Campaign c = srw::loadCampaignFile(SRW_TEST_DATA_DIR "/campaign/short_execute.yaml");
  return c;
}

void BM_CampaignSamples(benchmark::State& state) {
  const srw::Campaign& c = campaign();
  std::vector<int> pending(static_cast<std::size_t>(c.samples));
  for (int i = 0; i < c.samples; ++i) pending[static_cast<std::size_t>(i)] = i;
  int succeeded = 0;
  for (auto _ : state) {
    srw::runSamples(c, pending, static_cast<int>(state.range(0)),
                    [&](const nlohmann::json& record) { succeeded += record["outcome"] == "success"; });
  }
  benchmark::DoNotOptimize(succeeded);
  state.SetItemsProcessed(state.iterations() * c.samples);
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_CampaignSamples)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
