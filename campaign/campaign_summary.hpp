#pragma once
/// @file
/// A campaign's aggregate from its records (sorted by sample index, so it
/// does not depend on the order the samples finished in): the success rate
/// with its Wilson score interval, failures per criterion and per outcome,
/// percentiles of every figure, the worst samples with their seeds, and the
/// sensitivity of failure to each dispersed parameter (Spearman's rank
/// correlation between the parameter and the 0/1 failure indicator).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"

namespace srw {

struct Interval {
  double lower = 0.0, upper = 0.0;
};

/// Wilson score interval of a binomial proportion: successes k of n trials,
/// z the normal quantile (1.959964 for 95 %):
///   (p + z^2/2n -/+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n),  p = k/n.
/// n = 0 gives [0, 1].
Interval wilsonInterval(int successes, int trials, double z = 1.959963984540054);

/// The q-quantile (q in [0, 1]) of `values` by linear interpolation between
/// order statistics (Hyndman-Fan type 7, numpy's default). Empty: NaN.
double percentile(std::vector<double> values, double q);

/// Spearman's rank correlation (Pearson's on the ranks, ties given their
/// average rank). NaN when either variable is constant or n < 2.
double spearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

/// The summary (summary.json). `records` by sample index. The key
/// `timing` holds what depends on the machine (wall times); everything else
/// depends on the campaign file alone.
nlohmann::json summarizeCampaign(const Campaign& campaign, const std::map<int, nlohmann::json>& records,
                                 int worst_count = 5);

/// summary.md: the same, readable.
std::string summaryMarkdown(const nlohmann::json& summary);

/// samples.csv for the plots: sample, failed (0/1), every parameter and
/// figure (empty where null).
std::string samplesCsv(const std::map<int, nlohmann::json>& records);

/// A gnuplot script (pngcairo) reading `directory`/samples.csv: histograms
/// of the figures and a scatter plot of each varying parameter against the
/// key figure, failures marked. Returns the PNG names it writes in `names`.
std::string campaignPlotScript(const nlohmann::json& summary, const std::map<int, nlohmann::json>& records,
                               const std::string& directory, std::vector<std::string>& names);

}  // namespace srw
