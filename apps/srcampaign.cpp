// srcampaign: Monte-Carlo campaigns of capture plans and executions over
// dispersions, on threads and, unchanged, over MPI ranks. See --help.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "apps/support/app_main.hpp"
#include "apps/support/gnuplot.hpp"
#include "campaign/campaign_file.hpp"
#include "campaign/campaign_run.hpp"
#include "campaign/campaign_sample.hpp"
#include "campaign/campaign_summary.hpp"
#include "control/execution_report.hpp"
#include "core/joint_trajectory.hpp"
#include "core/output_file.hpp"
#include "core/parallel.hpp"
#include "planning/plan_report.hpp"

namespace {

using namespace srw;
using nlohmann::json;
namespace fs = std::filesystem;

std::string readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// --sample I: one sample alone, with the plan's and the run's full outputs.
int runOneSample(const Campaign& campaign, int index, const std::string& output_dir, bool force, bool quiet) {
  if (index < 0 || index >= campaign.samples)
    throw std::invalid_argument("--sample " + std::to_string(index) + ": the campaign has samples 0.." +
                                std::to_string(campaign.samples - 1));
  checkOutputDirectory(output_dir, force);
  StagedDirectory out(output_dir);
  SampleDetails details;
  const json record = runSample(campaign, index, &details);
  writeJsonAtomically(out.file("record.json"), record);
  std::vector<std::string> files{"record.json"};
  const Model& model = campaign.model;
  if (details.plan) {
    const CapturePlan& plan = *details.plan;
    // srplan's own outputs, written by the same module (planning/plan_report.hpp).
    // The target is the sample's perturbed one, the start the campaign file's.
    PlanReportInputs inputs{campaign.target_file + " (perturbed: record.json)", campaign.robot_file, campaign.file,
                            campaign.planner};
    json report = planReportJson(model, plan, inputs);
    if (plan.trajectory) {
      writeFileAtomically(out.file("trajectory.csv"), formatJointTrajectoryCsv(planTrajectory(model, plan)));
      writeFileAtomically(out.file("plan_history.csv"), planHistoryCsv(model, plan));
      files.insert(files.end(), {"trajectory.csv", "plan_history.csv"});
      report["trajectory"]["file"] = "trajectory.csv";
    }
    writeJsonAtomically(out.file("plan_report.json"), report);
    files.push_back("plan_report.json");
  }
  if (details.run && details.scenario) {
    writeFileAtomically(out.file("history.csv"), historyCsv(model, *details.run));
    writeJsonAtomically(out.file("summary.json"), summaryJson(model, *details.scenario, *details.run));
    files.insert(files.end(), {"history.csv", "summary.json"});
    std::string error;
    if (details.run->history.size() >= 2 &&
        apps::runGnuplot(plotScript(model, *details.scenario, out.path(), "history.csv"), error)) {
      for (const PlotFile& plot : plotFiles(model)) files.push_back(plot.name);
    } else if (!quiet) {
      std::fprintf(stderr, "srcampaign: no plots: %s\n", error.c_str());
    }
  }
  out.commit(OutputCommit::completes_the_run);
  if (!quiet) {
    std::printf("srcampaign: sample %d (seed %s): %s%s%s\n", index, finiteJsonText(record.value("seed", json()), "the seed", -1).c_str(),
                record["outcome"].get<std::string>().c_str(), record["reason"].get<std::string>().empty() ? "" : ": ",
                record["reason"].get<std::string>().c_str());
    std::printf("srcampaign: results in %s/:", output_dir.c_str());
    for (const std::string& f : files) std::printf(" %s", f.c_str());
    std::printf("\n");
  }
  return apps::kExitOk;
}

int runCampaign(const Campaign& campaign, const std::string& output_dir, int threads, int processes, bool resume,
                bool quiet) {
  const bool mpi = launchedUnderMpi();
  const fs::path dir(output_dir);
  const std::string records_file = (dir / "records.jsonl").string();
  std::map<int, json> done;
  // Under MPI only rank 0 looks at the directory: the others would race
  // with its first writes (and only its list of pending samples counts).
  const bool checks_output = !mpi || launcherRank() == 0;
  if (checks_output && fs::exists(records_file)) {
    if (!resume)
      throw std::invalid_argument("--output " + output_dir +
                                  " holds the records of an earlier run: add --resume to continue it, or choose "
                                  "another directory");
    if (fs::exists(dir / "campaign.yaml") && readText((dir / "campaign.yaml").string()) != campaign.text)
      throw std::invalid_argument("--resume: " + campaign.file + " differs from the campaign of " + output_dir +
                                  " (campaign.yaml there): a resumed campaign must be the same");
    done = readRecords(records_file, campaign.samples);
  } else if (checks_output && fs::exists(dir) && !fs::is_directory(dir)) {
    throw std::invalid_argument("--output " + output_dir + " is not a directory");
  } else if (checks_output && fs::exists(dir) && !fs::is_empty(dir) && !resume) {
    throw std::invalid_argument("--output " + output_dir + " exists and is not empty (and has no records to resume)");
  }
  std::vector<int> pending;
  for (int i = 0; i < campaign.samples; ++i)
    if (!done.count(i)) pending.push_back(i);

  std::optional<RecordLog> log;
  bool writer = !mpi;
  int succeeded = 0;
  for (const auto& [index, record] : done) succeeded += recordSucceeded(record);
  CampaignProgress progress(campaign.samples, static_cast<int>(done.size()), succeeded);
  const bool tty = isatty(fileno(stderr));
  auto finished = [&](const json& record) {
    log->append(record);
    const std::string line = progress.add(recordSucceeded(record));
    if (!quiet) std::fprintf(stderr, tty ? "\rsrcampaign: %s   " : "srcampaign: %s\n", line.c_str());
  };
  auto openLog = [&] {
    fs::create_directories(dir);
    writeFileAtomically((dir / "campaign.yaml").string(), campaign.text);
    log.emplace(records_file);
  };
  if (!quiet && !done.empty())
    std::fprintf(stderr, "srcampaign: resuming: %zu samples done, %zu to run\n", done.size(), pending.size());
  if (mpi) {
    // Only rank 0 writes; it opens the log before handing out work.
    bool opened = false;
    writer = runSamplesMpi(campaign, pending, threads, [&](const json& record) {
      if (!opened) {
        openLog();
        opened = true;
      }
      finished(record);
    });
    if (writer && !opened) openLog();
  } else if (processes > 1) {
    openLog();
    runSamplesInProcesses(campaign, pending, processes, finished);
  } else {
    openLog();
    runSamples(campaign, pending, threads, finished);
  }
  if (!writer) return apps::kExitOk;
  if (!quiet && tty) std::fprintf(stderr, "\n");
  log.reset();

  // The aggregate from the whole records file (this run's and earlier ones').
  const std::map<int, json> records = readRecords(records_file, campaign.samples);
  json summary = summarizeCampaign(campaign, records);
  summary["timing"]["parallelism"] = {{"mpi", mpi}, {"processes", processes}, {"threads", threads}};
  writeFileAtomically((dir / "samples.csv").string(), samplesCsv(records));
  writeJsonAtomically((dir / "summary.json").string(), summary);
  writeFileAtomically((dir / "summary.md").string(), summaryMarkdown(summary));
  std::string error;
  std::vector<std::string> plots;
  {
    const std::string plot_dir = (dir / "plots").string();
    checkOutputDirectory(plot_dir, false, "--output (its plots/)");
    StagedDirectory staged(plot_dir);
    const std::string script = campaignPlotScript(summary, records, staged.path(), plots);
    // The script reads samples.csv beside the plots.
    writeFileAtomically(staged.file("samples.csv"), samplesCsv(records));
    if (!plots.empty() && !apps::runGnuplot(script, error) && !quiet)
      std::fprintf(stderr, "srcampaign: no plots: %s\n", error.c_str());
    staged.commit(OutputCommit::completes_the_run);
  }
  if (!quiet) {
    const json& s = summary["success"];
    std::printf("srcampaign: %s: %d/%d samples succeeded", campaign.name.c_str(), s["count"].get<int>(),
                summary["completed"].get<int>());
    if (s["rate"].is_number())
      std::printf(" (%.1f %%, 95 %% Wilson interval %.1f .. %.1f %%)", 100.0 * s["rate"].get<double>(),
                  100.0 * s["wilson_95"][0].get<double>(), 100.0 * s["wilson_95"][1].get<double>());
    std::printf("\nsrcampaign: results in %s/ (records.jsonl, summary.json, summary.md, samples.csv, plots/ %zu PNG)\n",
                output_dir.c_str(), plots.size());
  }
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srcampaign: a Monte-Carlo campaign of captures: plan, execute on the full nonlinear plant and verify\n"
      "every sample of a campaign file's dispersions, then aggregate.\n"
      "  srcampaign CAMPAIGN.yaml --output DIR [--threads N] [--resume]\n"
      "  srcampaign CAMPAIGN.yaml --sample I --output DIR       one sample alone, with its full outputs\n"
      "  mpirun -np N srcampaign CAMPAIGN.yaml --output DIR     the same over MPI ranks (rank 0 writes)\n"
      "Writes DIR/records.jsonl (one JSON line per sample, appended as each ends), DIR/campaign.yaml,\n"
      "and at the end DIR/summary.json, DIR/summary.md, DIR/samples.csv, DIR/plots/*.png.\n"
      "Exit codes: 0 campaign done (whatever its success rate), 2 bad input, 3 internal error;\n"
      "SIGINT/SIGTERM: 130/143, the records so far kept (continue with --resume)."};
  std::string campaign_file, output_dir;
  int threads = 0, processes = 0, sample = -1, samples = 0;
  bool resume = false, quiet = false, force = false;
  app.add_option("campaign", campaign_file, "campaign file (YAML, srw-campaign/1)")->required();
  app.add_option("--output,-o", output_dir, "output directory")->required();
  app.add_option("--threads,-j", threads,
                 "worker threads per process (default: the hardware's for execute_only, 1 when planning)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--processes,-p", processes,
                 "worker processes on this machine (default: the hardware's when planning, since Ipopt must not "
                 "solve twice at once in one process; 1 for execute_only)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--samples", samples, "run only the first N samples of the file's (the same samples: i's numbers "
                                       "depend on the seed and i alone)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--resume", resume, "continue the campaign in DIR: skip the samples already recorded");
  app.add_option("--sample", sample, "run sample I alone and write its plan and run in full")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--force", force, "--sample: replace an output directory the workbench did not write");
  app.add_flag("--quiet,-q", quiet, "no progress or summary lines");
  if (const auto exit_code = apps::parseCommandLine(app, argc, argv)) return *exit_code;
  return apps::runApp("srcampaign", [&] {
    Campaign campaign = loadCampaignFile(campaign_file);
    if (samples > 0) {
      if (samples > campaign.samples)
        throw std::invalid_argument("--samples " + std::to_string(samples) + ": the campaign has only " +
                                    std::to_string(campaign.samples));
      campaign.samples = samples;
    }
    if (sample >= 0) {
      if (resume) throw std::invalid_argument("--sample and --resume do not go together");
      return runOneSample(campaign, sample, output_dir, force, quiet);
    }
    // Planning samples run in processes (Ipopt is not thread-safe), the
    // others on threads, unless told otherwise.
    const bool plans = campaign.mode != CampaignMode::ExecuteOnly;
    if (processes == 0) processes = plans && threads == 0 && !launchedUnderMpi() ? threadCount(0) : 1;
    if (threads == 0) threads = plans ? 1 : threadCount(0);
    if (launchedUnderMpi() && processes > 1)
      throw std::invalid_argument("--processes: under MPI the ranks are the processes (use --threads within them)");
    if (plans && threads > 1 && !quiet)
      std::fprintf(stderr, "srcampaign: note: %d threads per process plan one at a time in the optimiser (Ipopt is "
                           "not thread-safe); --processes runs them in parallel\n", threads);
    return runCampaign(campaign, output_dir, threads, processes, resume, quiet);
  });
}
