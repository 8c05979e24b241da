#include "campaign/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace srw {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

double valueOf(const json& record, const char* group, const std::string& key) {
  if (!record.contains(group) || !record[group].contains(key) || !record[group][key].is_number()) return kNaN;
  return record[group][key].get<double>();
}

std::vector<std::string> keysOf(const std::map<int, json>& records, const char* group) {
  std::vector<std::string> keys;
  for (const auto& [index, record] : records)
    if (record.contains(group))
      for (auto it = record[group].begin(); it != record[group].end(); ++it)
        if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
  return keys;
}

// Average ranks from 1, ties sharing the mean of their positions.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = average;
    i = j + 1;
  }
  return r;
}

int outcomeRank(const json& record) {
  const std::string outcome = record.value("outcome", "error");
  return outcome == "success" ? 2 : (outcome == "failure" ? 1 : 0);
}

}  // namespace

Interval wilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = p + z2 / (2.0 * n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  const double denominator = 1.0 + z2 / n;
  // At k = 0 and k = n the closed form's bound is 0 or 1 exactly; round-off
  // would leave 1e-15 there.
  return {successes == 0 ? 0.0 : std::max(0.0, (centre - half) / denominator),
          successes == trials ? 1.0 : std::min(1.0, (centre + half) / denominator)};
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double spearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return kNaN;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n, my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

json summarizeCampaign(const Campaign& campaign, const std::map<int, json>& records, int worst_count) {
  json summary;
  summary["format"] = "srw-campaign-summary/1";
  summary["campaign"] = campaign.name;
  summary["mode"] = campaignModeName(campaign.mode);
  summary["seed"] = campaign.seed;
  summary["samples"] = campaign.samples;
  summary["completed"] = records.size();
  int successes = 0;
  json outcomes = {{"success", 0}, {"failure", 0}, {"error", 0}, {"timed_out", 0}};
  json by_criterion = json::object();
  for (const auto& [index, record] : records) {
    const std::string outcome = record.value("outcome", "error");
    outcomes[outcome] = outcomes.value(outcome, 0) + 1;
    if (outcome == "success") ++successes;
    for (const auto& criterion : record.value("failed", json::array()))
      by_criterion[criterion.get<std::string>()] = by_criterion.value(criterion.get<std::string>(), 0) + 1;
  }
  const int n = static_cast<int>(records.size());
  const Interval wilson = wilsonInterval(successes, n);
  summary["success"] = {{"count", successes},
                        {"rate", n ? number(static_cast<double>(successes) / n) : json(nullptr)},
                        {"wilson_95", {wilson.lower, wilson.upper}}};
  summary["outcomes"] = outcomes;
  summary["failures_by_criterion"] = by_criterion;

  json figures = json::object();
  for (const std::string& key : keysOf(records, "figures")) {
    std::vector<double> values;
    for (const auto& [index, record] : records) {
      const double v = valueOf(record, "figures", key);
      if (std::isfinite(v)) values.push_back(v);
    }
    json f = {{"count", values.size()}};
    if (!values.empty()) {
      f["min"] = *std::min_element(values.begin(), values.end());
      for (const auto& [name, q] : std::vector<std::pair<const char*, double>>{{"p05", 0.05}, {"p50", 0.5}, {"p95", 0.95}})
        f[name] = percentile(values, q);
      f["max"] = *std::max_element(values.begin(), values.end());
      f["mean"] = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    }
    figures[key] = f;
  }
  summary["figures"] = figures;

  // Worst first: errors and time-outs, failures (most criteria failed),
  // then by the key figure (the grasp error; execute_only: the tracking error).
  const std::string key_figure =
      campaign.mode == CampaignMode::ExecuteOnly ? "peak_tracking_error_rad" : "final_position_error_m";
  std::vector<const json*> order;
  for (const auto& [index, record] : records) order.push_back(&record);
  std::stable_sort(order.begin(), order.end(), [&](const json* a, const json* b) {
    if (outcomeRank(*a) != outcomeRank(*b)) return outcomeRank(*a) < outcomeRank(*b);
    const std::size_t fa = a->value("failed", json::array()).size(), fb = b->value("failed", json::array()).size();
    if (fa != fb) return fa > fb;
    const double va = valueOf(*a, "figures", key_figure), vb = valueOf(*b, "figures", key_figure);
    return (std::isnan(vb) ? -1.0 : vb) < (std::isnan(va) ? -1.0 : va);
  });
  json worst = json::array();
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < worst_count; ++k) {
    const json& r = *order[k];
    worst.push_back({{"sample", r["sample"]},
                     {"seed", r.value("seed", json(nullptr))},
                     {"outcome", r["outcome"]},
                     {"reason", r.value("reason", "")},
                     {key_figure, number(valueOf(r, "figures", key_figure))}});
  }
  summary["worst"] = worst;
  summary["worst_by"] = key_figure;

  // Sensitivity: Spearman between each varying parameter and failure (and
  // the key figure), over the samples that have both.
  json sensitivity = json::object();
  for (const std::string& key : keysOf(records, "parameters")) {
    std::vector<double> x, failure, xf, figure;
    for (const auto& [index, record] : records) {
      const double v = valueOf(record, "parameters", key);
      if (!std::isfinite(v)) continue;
      x.push_back(v);
      failure.push_back(record.value("outcome", "error") == "success" ? 0.0 : 1.0);
      const double y = valueOf(record, "figures", key_figure);
      if (std::isfinite(y)) {
        xf.push_back(v);
        figure.push_back(y);
      }
    }
    const bool varies = !x.empty() && *std::max_element(x.begin(), x.end()) > *std::min_element(x.begin(), x.end());
    if (!varies) continue;
    sensitivity[key] = {{"spearman_failure", number(spearmanCorrelation(x, failure))},
                        {"spearman_" + key_figure, number(spearmanCorrelation(xf, figure))}};
  }
  summary["sensitivity"] = sensitivity;

  std::vector<double> walls;
  for (const auto& [index, record] : records)
    if (record.contains("wall_time_s") && record["wall_time_s"].is_number()) walls.push_back(record["wall_time_s"]);
  summary["timing"] = {{"sample_wall_time_s",
                        {{"sum", std::accumulate(walls.begin(), walls.end(), 0.0)},
                         {"p50", number(percentile(walls, 0.5))},
                         {"max", walls.empty() ? json(nullptr) : json(*std::max_element(walls.begin(), walls.end()))}}}};
  return summary;
}

std::string summaryMarkdown(const json& s) {
  std::ostringstream md;
  md.precision(4);
  md << "# Campaign " << s["campaign"].get<std::string>() << " (" << s["mode"].get<std::string>() << ")\n\n";
  md << s["completed"] << " of " << s["samples"] << " samples, seed " << s["seed"] << ".\n\n";
  const json& success = s["success"];
  md << "**Success: " << success["count"] << " / " << s["completed"];
  if (success["rate"].is_number())
    md << " = " << 100.0 * success["rate"].get<double>() << " %** (95 % Wilson interval "
       << 100.0 * success["wilson_95"][0].get<double>() << " .. " << 100.0 * success["wilson_95"][1].get<double>()
       << " %)\n\n";
  else
    md << "**\n\n";
  md << "| outcome | samples |\n|---|---|\n";
  for (auto it = s["outcomes"].begin(); it != s["outcomes"].end(); ++it) md << "| " << it.key() << " | " << it.value() << " |\n";
  md << "\n| failed criterion | samples |\n|---|---|\n";
  for (auto it = s["failures_by_criterion"].begin(); it != s["failures_by_criterion"].end(); ++it)
    md << "| " << it.key() << " | " << it.value() << " |\n";
  md << "\n## Figures\n\n| figure | n | min | p05 | p50 | p95 | max |\n|---|---|---|---|---|---|---|\n";
  for (auto it = s["figures"].begin(); it != s["figures"].end(); ++it) {
    const json& f = it.value();
    md << "| " << it.key() << " | " << f["count"];
    for (const char* k : {"min", "p05", "p50", "p95", "max"}) {
      md << " | ";
      if (f.contains(k)) md << f[k].get<double>();
    }
    md << " |\n";
  }
  md << "\n## Worst samples (by " << s["worst_by"].get<std::string>() << ")\n\n| sample | seed | outcome | reason |\n|---|---|---|---|\n";
  for (const json& w : s["worst"])
    md << "| " << w["sample"] << " | " << w["seed"] << " | " << w["outcome"].get<std::string>() << " | "
       << w["reason"].get<std::string>() << " |\n";
  md << "\nRerun one: `srcampaign CAMPAIGN.yaml --sample I --output DIR`.\n";
  md << "\n## Sensitivity (Spearman rank correlation)\n\n| parameter | with failure | with " << s["worst_by"].get<std::string>()
     << " |\n|---|---|---|\n";
  for (auto it = s["sensitivity"].begin(); it != s["sensitivity"].end(); ++it) {
    md << "| " << it.key();  // "-": not defined (every sample succeeded, or the figure is constant)
    for (auto v = it.value().begin(); v != it.value().end(); ++v) {
      md << " | ";
      if (v.value().is_number()) md << v.value().get<double>();
      else md << "-";
    }
    md << " |\n";
  }
  return md.str();
}

std::string samplesCsv(const std::map<int, json>& records) {
  const std::vector<std::string> parameters = keysOf(records, "parameters"), figures = keysOf(records, "figures");
  std::ostringstream csv;
  csv.precision(10);
  csv << "sample,failed";
  for (const std::string& k : parameters) csv << "," << k;
  for (const std::string& k : figures) csv << "," << k;
  csv << "\n";
  for (const auto& [index, record] : records) {
    csv << index << "," << (record.value("outcome", "error") == "success" ? 0 : 1);
    for (const std::string& k : parameters) {
      const double v = valueOf(record, "parameters", k);
      csv << ",";
      if (std::isfinite(v)) csv << v;
    }
    for (const std::string& k : figures) {
      const double v = valueOf(record, "figures", k);
      csv << ",";
      if (std::isfinite(v)) csv << v;
    }
    csv << "\n";
  }
  return csv.str();
}

std::string campaignPlotScript(const json& summary, const std::map<int, json>& records, const std::string& directory,
                               std::vector<std::string>& names) {
  const std::vector<std::string> parameters = keysOf(records, "parameters"), figures = keysOf(records, "figures");
  const std::string data = directory + "/samples.csv";
  std::ostringstream g;
  g << "set terminal pngcairo size 900,600 font 'sans,10'\nset datafile separator ','\nset datafile missing ''\n"
       "set grid\nset key top right\nset style fill solid 0.6 border -1\n";
  const int first_figure = 3 + static_cast<int>(parameters.size());
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const json& f = summary["figures"][figures[k]];
    if (!f.contains("min") || f["count"].get<int>() < 2) continue;
    const double lo = f["min"], hi = f["max"];
    if (!(hi > lo)) continue;
    const double width = (hi - lo) / 20.0;
    const std::string name = "histogram_" + figures[k] + ".png";
    names.push_back(name);
    const int column = first_figure + static_cast<int>(k);
    g << "set output '" << directory << "/" << name << "'\nset title 'Campaign: " << figures[k]
      << " over the samples'\nset xlabel '" << figures[k] << "'\nset ylabel 'samples'\nwidth = " << width
      << "\nbin(x) = width * floor((x - " << lo << ") / width) + " << lo << " + width / 2\nset boxwidth width\n"
      << "plot '" << data << "' using (bin($" << column << ")):(1.0) every ::1 smooth frequency with boxes title '"
      << figures[k] << "'\n";
  }
  const std::string key = summary["worst_by"];
  const auto key_it = std::find(figures.begin(), figures.end(), key);
  if (key_it != figures.end()) {
    const int key_column = first_figure + static_cast<int>(key_it - figures.begin());
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      if (!summary["sensitivity"].contains(parameters[k])) continue;  // constant
      const std::string name = "scatter_" + parameters[k] + ".png";
      names.push_back(name);
      const int column = 3 + static_cast<int>(k);
      g << "set output '" << directory << "/" << name << "'\nset title '" << key << " against " << parameters[k]
        << "'\nset xlabel '" << parameters[k] << "'\nset ylabel '" << key << "'\nplot '" << data << "' using ($2 == 0 ? $"
        << column << " : 1/0):" << key_column << " every ::1 with points pt 7 lc rgb 'forest-green' title 'success', '' using ($2 == 1 ? $"
        << column << " : 1/0):" << key_column << " every ::1 with points pt 7 lc rgb 'red' title 'failure'\n";
    }
  }
  return g.str();
}

}  // namespace srw
