#include "eval/bench_suite_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "eval/bench_acceptance.hpp"

namespace stepaside::eval {

namespace {

// summary.json's metrics in the order results.csv gives them (run_metrics.hpp documents them).
const std::vector<std::string> kMetricColumns = {
    "collisions",          "min_clearance_m",        "min_static_clearance_m",
    "time_in_personal_space_s", "time_in_social_space_s",
    "mean_extra_travel_time_s", "max_extra_travel_time_s", "mean_path_deviation_m", "max_path_deviation_m",
    "mean_lowest_speed_mps", "task",                 "success",                  "time_to_goal_s",
    "final_goal_distance_m", "return_to_home_error_m", "return_to_home_yaw_error_deg", "time_yielding_s",
    "behaviour_switches",  "avoidance_episodes",     "reaction_margin_s",        "lowest_reaction_margin_s"};

const std::vector<std::string> kStageColumns = {"odometry_ms_median", "perception_ms_median", "prediction_ms_median",
                                                "avoidance_ms_median", "planning_ms_median", "total_ms_median",
                                                "total_ms_p99"};

// A key metric of the tables: its mean over a group's runs and its worst run.
struct KeyMetric {
  const char* key;
  const char* label;
  bool higher_is_worse;
};
const std::vector<KeyMetric> kKeyMetrics = {{"min_clearance_m", "min. clearance, m", false},
                                            {"mean_extra_travel_time_s", "extra travel time, s", true},
                                            {"mean_path_deviation_m", "path deviation, m", true},
                                            {"time_in_personal_space_s", "in personal space, s", true},
                                            {"avoidance_episodes", "avoid cycles", true},
                                            {"reaction_margin_s", "reaction margin, s", false},
                                            {"time_yielding_s", "yielding, s", true},
                                            {"total_ms_median", "cycle, ms (median)", true},
                                            {"real_time_factor", "real-time factor", false}};
// The ones index.html draws.
const std::vector<std::string> kCharted = {"min_clearance_m", "mean_extra_travel_time_s", "mean_path_deviation_m",
                                           "time_in_personal_space_s"};

std::string number(double v) { return fmt::format("{}", v); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string json_cell(const nlohmann::json& v) {
  if (v.is_null()) return {};
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

struct Stat {
  int n = 0;
  double sum = 0.0, worst = 0.0;
};

// The runs of one scenario by controller and perception, in bench order.
struct Group {
  std::string controller, perception;
  std::vector<const BenchRun*> runs;
  std::string label() const { return perception == "none" ? controller : controller + " (" + perception + ")"; }

  int failed() const {
    return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const BenchRun* r) { return !r->ok; }));
  }
  Stat stat(const KeyMetric& m) const {
    Stat s;
    for (const BenchRun* r : runs)
      if (auto v = run_value(*r, m.key)) {
        s.worst = s.n == 0 ? *v : (m.higher_is_worse ? std::max(s.worst, *v) : std::min(s.worst, *v));
        s.sum += *v;
        ++s.n;
      }
    return s;
  }
  double total(const char* key) const {
    double t = 0.0;
    for (const BenchRun* r : runs) t += run_value(*r, key).value_or(0.0);
    return t;
  }
  int count_if_positive(const char* key) const {
    return static_cast<int>(std::count_if(runs.begin(), runs.end(), [&](const BenchRun* r) { return run_value(*r, key).value_or(0.0) > 0.0; }));
  }
};

std::vector<Group> groups_of(const BenchResult& result, const std::string& scenario) {
  std::vector<Group> groups;
  for (const BenchRun& r : result.runs) {
    if (r.scenario != scenario) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.controller == r.controller && g.perception == r.perception; });
    if (it == groups.end()) it = groups.insert(groups.end(), Group{r.controller, r.perception, {}});
    it->runs.push_back(&r);
  }
  return groups;
}

std::vector<std::string> scenario_names(const BenchResult& result) {
  std::vector<std::string> names;
  for (const BenchRun& r : result.runs)
    if (std::find(names.begin(), names.end(), r.scenario) == names.end()) names.push_back(r.scenario);
  return names;
}

// The cells of a scenario table row, after the group's label.
std::vector<std::string> row_cells(const Group& g) {
  std::vector<std::string> cells;
  const int ok = static_cast<int>(g.runs.size()) - g.failed();
  cells.push_back(fmt::format("{}", g.runs.size()));
  cells.push_back(fmt::format("{}", g.failed()));
  cells.push_back(fmt::format("{:g} ({} runs)", g.total("collisions"), g.count_if_positive("collisions")));
  cells.push_back(ok ? fmt::format("{:.0f} %", 100.0 * g.total("success") / ok) : std::string("-"));
  for (const KeyMetric& m : kKeyMetrics) {
    const Stat s = g.stat(m);
    cells.push_back(s.n ? fmt::format("{:.2f} / {:.2f}", s.sum / s.n, s.worst) : std::string("-"));
  }
  return cells;
}

std::vector<std::string> header_cells() {
  std::vector<std::string> h = {"controller", "runs", "failed", "collisions", "success"};
  for (const KeyMetric& m : kKeyMetrics) h.push_back(m.label);
  return h;
}

std::string failed_runs_md(const BenchResult& result) {
  // Identical errors are listed once with their runs.
  std::map<std::string, std::vector<std::string>> by_error;
  for (const BenchRun& r : result.runs)
    if (!r.ok) by_error[r.error].push_back(fmt::format("{} {}-{} seed {}", r.scenario, r.controller, r.perception, r.seed));
  if (by_error.empty()) return {};
  std::string out = "## Failed runs\n\n";
  for (const auto& [error, runs] : by_error) {
    out += fmt::format("- {} run(s): `{}`\n", runs.size(), error);
    out += fmt::format("  ({}{})\n", fmt::join(runs.begin(), runs.begin() + std::min<std::ptrdiff_t>(6, static_cast<std::ptrdiff_t>(runs.size())), "; "),
                       runs.size() > 6 ? "; ..." : "");
  }
  return out + "\n";
}

std::string run_target(const BenchRun& r) {
  const char* file = !r.ok ? "error.txt" : (r.report ? "report.html" : "summary.json");
  return (r.dir / file).generic_string();
}

// A bar per group (the mean) with a whisker to the worst run.
std::string bar_chart(const std::vector<Group>& groups, const KeyMetric& m) {
  struct Bar {
    std::string label;
    double mean, worst;
  };
  std::vector<Bar> bars;
  double top = 0.0;
  for (const Group& g : groups) {
    const Stat s = g.stat(m);
    if (!s.n) continue;
    bars.push_back({g.label(), s.sum / s.n, s.worst});
    top = std::max({top, bars.back().mean, bars.back().worst});
  }
  if (bars.empty()) return {};
  if (top <= 0.0) top = 1.0;
  const double bar_w = 46.0, gap = 18.0, plot_h = 140.0, x0 = 40.0, y0 = 20.0;
  const double width = x0 + static_cast<double>(bars.size()) * (bar_w + gap) + gap;
  std::string svg = fmt::format(
      "<svg class=\"chart\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" role=\"img\">"
      "<title>{}</title><text x=\"4\" y=\"13\" class=\"ct\">{} (bar: mean, whisker: worst run)</text>"
      "<line x1=\"{:.0f}\" y1=\"{:.0f}\" x2=\"{:.0f}\" y2=\"{:.0f}\" class=\"axis\"/>"
      "<text x=\"{:.0f}\" y=\"{:.0f}\" class=\"tick\" text-anchor=\"end\">{:.2g}</text>",
      width, plot_h + 70, width, plot_h + 70, html_escape(m.label), html_escape(m.label), x0, y0 + plot_h, width,
      y0 + plot_h, x0 - 4, y0 + 8, top);
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const double x = x0 + gap + static_cast<double>(i) * (bar_w + gap);
    const double h = plot_h * std::max(0.0, b.mean) / top;
    const double wy = y0 + plot_h - plot_h * std::max(0.0, b.worst) / top;
    const double cx = x + bar_w / 2, base = y0 + plot_h;
    svg += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.0f}\" height=\"{:.1f}\" class=\"bar c{}\"><title>{}: mean {:.3g}, "
        "worst {:.3g}</title></rect>",
        x, base - h, bar_w, h, i % 6, html_escape(b.label), b.mean, b.worst);
    svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" class=\"whisker\"/>"
                       "<line x1=\"{3:.1f}\" y1=\"{2:.1f}\" x2=\"{4:.1f}\" y2=\"{2:.1f}\" class=\"whisker\"/>",
                       cx, base - h, wy, x + bar_w / 4, x + 3 * bar_w / 4);
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"val\" text-anchor=\"middle\">{:.2f}</text>", cx + 12,
                       base - h - 3, b.mean);
    svg += fmt::format("<text x=\"{0:.1f}\" y=\"{1:.1f}\" class=\"tick\" text-anchor=\"end\" "
                       "transform=\"rotate(-30 {0:.1f} {1:.1f})\">{2}</text>",
                       cx, base + 14, html_escape(b.label));
  }
  return svg + "</svg>";
}

std::string header_md(const Suite& suite, const BenchOptions& o, const BenchResult& r) {
  int failed = 0;
  for (const BenchRun& run : r.runs) failed += run.ok ? 0 : 1;
  return fmt::format(
      "suite `{}`, seeds 1..{}, perception {}, {} jobs: {} runs ({} failed), {} counterfactual runs, {:.0f} s wall "
      "({:.1f} runs/min)",
      suite.file.generic_string(), o.seeds, fmt::join(o.perceptions, ","), o.jobs, r.runs.size(), failed,
      r.counterfactual_runs, r.wall_s, r.wall_s > 0 ? 60.0 * static_cast<double>(r.runs.size()) / r.wall_s : 0.0);
}

}  // namespace

std::vector<std::string> results_columns(const BenchResult& result) {
  std::vector<std::string> cols = {"scenario", "controller", "perception", "seed", "status", "error"};
  cols.insert(cols.end(), kMetricColumns.begin(), kMetricColumns.end());
  std::set<std::string> extra;  // a metric added later still gets its column
  for (const BenchRun& r : result.runs)
    if (r.metrics.is_object())
      for (const auto& [key, value] : r.metrics.items())
        if (!value.is_structured() &&
            std::find(kMetricColumns.begin(), kMetricColumns.end(), key) == kMetricColumns.end())
          extra.insert(key);
  cols.insert(cols.end(), extra.begin(), extra.end());
  cols.push_back("people_blocked");
  cols.insert(cols.end(), kStageColumns.begin(), kStageColumns.end());
  for (const char* c : {"real_time_factor", "wall_s", "run_dir"}) cols.push_back(c);
  return cols;
}

void write_results_csv(const BenchResult& result, const std::filesystem::path& path) {
  const std::vector<std::string> cols = results_columns(result);
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  out << fmt::format("{}\n", fmt::join(cols, ","));
  for (const BenchRun& r : result.runs) {
    std::vector<std::string> row;
    const auto stage = [&](const std::string& col) -> std::string {
      const auto& s = col == "total_ms_p99" ? r.stage_p99_ms : r.stage_median_ms;
      if (!r.ok || !s) return {};
      if (col == "odometry_ms_median") return number(s->odometry);
      if (col == "perception_ms_median") return number(s->perception);
      if (col == "prediction_ms_median") return number(s->prediction);
      if (col == "avoidance_ms_median") return number(s->avoidance);
      if (col == "planning_ms_median") return number(s->planning);
      return number(s->total);
    };
    for (const std::string& c : cols) {
      if (c == "scenario") row.push_back(r.scenario);
      else if (c == "controller") row.push_back(r.controller);
      else if (c == "perception") row.push_back(r.perception);
      else if (c == "seed") row.push_back(std::to_string(r.seed));
      else if (c == "status") row.push_back(r.ok ? "ok" : "failed");
      else if (c == "error") row.push_back(r.error);
      else if (c == "people_blocked") row.push_back(r.ok ? number(*run_value(r, c)) : std::string());
      else if (c.find("_ms_") != std::string::npos) row.push_back(stage(c));
      else if (c == "real_time_factor") row.push_back(r.ok ? number(r.real_time_factor) : std::string());
      else if (c == "wall_s") row.push_back(number(r.wall_s));
      else if (c == "run_dir") row.push_back(r.dir.generic_string());
      else row.push_back(r.ok && r.metrics.contains(c) ? json_cell(r.metrics[c]) : std::string());
    }
    for (std::string& f : row) f = csv_field(f);
    out << fmt::format("{}\n", fmt::join(row, ","));
  }
}

void write_summary_md(const Suite& suite, const BenchOptions& options, const BenchResult& result,
                      const std::filesystem::path& path) {
  std::string md = "# stepaside bench\n\n" + header_md(suite, options, result) + ".\n\n";
  md += "## Acceptance (issue 7)\n\n| criterion | verdict | numbers |\n|---|---|---|\n";
  for (const AcceptanceLine& l : evaluate_acceptance(suite, result))
    md += fmt::format("| {} | **{}** | {} |\n", l.criterion, to_string(l.verdict), l.numbers);
  md += "\n";
  if (!result.skipped.empty()) {
    md += "## Skipped scenarios\n\n";
    for (const SkippedScenario& s : result.skipped) md += fmt::format("- {}: skipped: {}\n", s.name, s.reason);
    md += "\n";
  }
  md += failed_runs_md(result);
  md += "## Per scenario\n\nEach cell is the mean over the controller's runs / its worst run (lowest clearance, "
        "margin and real-time factor; highest otherwise). Collisions: total (runs with any). docs/benchmark.md "
        "explains each figure.\n\n";
  const std::vector<std::string> header = header_cells();
  for (const std::string& name : scenario_names(result)) {
    md += fmt::format("### {}\n\n| {} |\n|", name, fmt::join(header, " | "));
    for (std::size_t i = 0; i < header.size(); ++i) md += "---|";
    md += "\n";
    for (const Group& g : groups_of(result, name))
      md += fmt::format("| {} | {} |\n", g.label(), fmt::join(row_cells(g), " | "));
    md += "\n";
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  out << md;
}

void write_index_html(const Suite& suite, const BenchOptions& options, const BenchResult& result,
                      const std::filesystem::path& path) {
  std::string h =
      "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>stepaside bench</title><style>"
      "body{font:14px system-ui,sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;margin:.5em 0}"
      "td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}td:first-child,th:first-child{text-align:left}"
      ".PASS{background:#d8f5d0}.FAIL{background:#f8d4d0}.NA{background:#eee}.chart{margin:4px 12px 4px 0}"
      ".bar{opacity:.85}.c0{fill:#4878cf}.c1{fill:#e8833a}.c2{fill:#6acc65}.c3{fill:#d65f5f}.c4{fill:#956cb4}"
      ".c5{fill:#8c613c}.whisker{stroke:#222;stroke-width:1.5}.axis{stroke:#888}.tick{font-size:10px;fill:#444}"
      ".val{font-size:10px}.ct{font-size:12px;font-weight:600}.runs a{margin-right:.4em}.failed{color:#b00}"
      "</style></head><body><h1>stepaside bench</h1>";
  h += "<p>" + html_escape(header_md(suite, options, result)) + ".</p>";
  h += "<h2>Acceptance (issue 7)</h2><table><tr><th>criterion</th><th>verdict</th><th>numbers</th></tr>";
  for (const AcceptanceLine& l : evaluate_acceptance(suite, result)) {
    const std::string v = to_string(l.verdict);
    h += fmt::format("<tr><td>{}</td><td class=\"{}\">{}</td><td style=\"text-align:left\">{}</td></tr>", html_escape(l.criterion),
                     v == "N/A" ? "NA" : v, v, html_escape(l.numbers));
  }
  h += "</table>";
  if (!result.skipped.empty()) {
    h += "<h2>Skipped scenarios</h2><ul>";
    for (const SkippedScenario& s : result.skipped)
      h += fmt::format("<li>{}: skipped: {}</li>", html_escape(s.name), html_escape(s.reason));
    h += "</ul>";
  }
  const std::vector<std::string> header = header_cells();
  for (const std::string& name : scenario_names(result)) {
    const std::vector<Group> groups = groups_of(result, name);
    h += fmt::format("<h2 id=\"{0}\">{0}</h2><table><tr>", html_escape(name));
    for (const std::string& c : header) h += "<th>" + html_escape(c) + "</th>";
    h += "</tr>";
    for (const Group& g : groups) {
      h += "<tr><td>" + html_escape(g.label()) + "</td>";
      for (const std::string& c : row_cells(g)) h += "<td>" + html_escape(c) + "</td>";
      h += "</tr>";
    }
    h += "</table><div>";
    for (const std::string& key : kCharted)
      for (const KeyMetric& m : kKeyMetrics)
        if (key == m.key) h += bar_chart(groups, m);
    h += "</div><div class=\"runs\">";
    for (const Group& g : groups) {
      h += "<p><b>" + html_escape(g.label()) + "</b>: ";
      for (const BenchRun* r : g.runs)
        h += fmt::format("<a href=\"{}\"{}>seed {}</a>", html_escape(run_target(*r)),
                         r->ok ? "" : " class=\"failed\" title=\"" + html_escape(r->error) + "\"", r->seed);
      h += "</p>";
    }
    h += "</div>";
  }
  h += "<p>Per-run files: runs/&lt;scenario&gt;/&lt;controller&gt;-&lt;perception&gt;/seedNNN/ (summary.json, "
       "report.html; error.txt for a failed run). All runs: results.csv.</p></body></html>\n";
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  out << h;
}

}  // namespace stepaside::eval
