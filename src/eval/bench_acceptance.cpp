#include "eval/bench_acceptance.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>

namespace stepaside::eval {

namespace {

using Filter = std::function<bool(const BenchRun&)>;

std::vector<const BenchRun*> select(const BenchResult& r, const Filter& keep) {
  std::vector<const BenchRun*> out;
  for (const BenchRun& run : r.runs)
    if (keep(run)) out.push_back(&run);
  return out;
}

int failed(const std::vector<const BenchRun*>& runs) {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const BenchRun* r) { return !r->ok; }));
}

// Mean of a figure over the runs that have it.
std::optional<double> mean_of(const std::vector<const BenchRun*>& runs, const std::string& key) {
  double sum = 0.0;
  int n = 0;
  for (const BenchRun* r : runs)
    if (auto v = run_value(*r, key)) {
      sum += *v;
      ++n;
    }
  return n ? std::optional<double>(sum / n) : std::nullopt;
}

std::string fmt_opt(const std::optional<double>& v, const char* unit = "") {
  return v ? fmt::format("{:.3g}{}", *v, unit) : std::string("-");
}

std::string failures_note(int n_failed) {
  return n_failed ? fmt::format("; {} run(s) failed (see Failed runs)", n_failed) : std::string();
}

const SuiteScenario* entry_of(const Suite& suite, const std::string& name) {
  for (const SuiteScenario& e : suite.scenarios)
    if (e.name == name) return &e;
  return nullptr;
}

struct Context {
  const Suite& suite;
  const BenchResult& result;
  const AcceptanceConfig& a;
  std::vector<AcceptanceLine> lines;

  void add(std::string criterion, Verdict v, std::string numbers) {
    lines.push_back({std::move(criterion), v, std::move(numbers)});
  }
  bool flag(const BenchRun& r, bool SuiteScenario::*f) const {
    const SuiteScenario* e = entry_of(suite, r.scenario);
    return e != nullptr && e->*f;
  }
  std::vector<const BenchRun*> runs(const std::string& controller, const std::string& perception,
                                    const Filter& extra = {}) const {
    return select(result, [&](const BenchRun& r) {
      return r.controller == controller && r.perception == perception && (!extra || extra(r));
    });
  }
};

// Share of `runs` for which `good` holds; a failed run is never good.
void share_line(Context& c, const std::string& criterion, const std::vector<const BenchRun*>& runs, double required,
                const std::function<bool(const BenchRun&)>& good, const std::string& what) {
  if (runs.empty()) return c.add(criterion, Verdict::kNotApplicable, "no such runs");
  int n_good = 0, n_bad = 0;
  std::vector<std::string> bad;  // the first few, to look at
  for (const BenchRun* r : runs) {
    if (!r->ok) continue;
    if (good(*r)) {
      ++n_good;
    } else if (++n_bad <= 4) {
      bad.push_back(fmt::format("{} seed {}", r->scenario, r->seed));
    }
  }
  const double share = static_cast<double>(n_good) / static_cast<double>(runs.size());
  std::string numbers = fmt::format("{} of {} runs {} ({:.0f} %, need {:.0f} %)", n_good, runs.size(), what,
                                    100.0 * share, 100.0 * required);
  if (!bad.empty()) numbers += fmt::format("; not: {}{}", fmt::join(bad, ", "), n_bad > 4 ? ", ..." : "");
  numbers += failures_note(failed(runs));
  c.add(criterion, share + 1e-12 >= required ? Verdict::kPass : Verdict::kFail, numbers);
}

void proactive_lines(Context& c, const std::string& p) {
  const AcceptanceConfig& a = c.a;
  const auto all = c.runs("proactive", p);
  share_line(c, fmt::format("proactive ({}): no collision in any run", p), all, 1.0,
             [](const BenchRun& r) { return run_value(r, "collisions").value_or(1.0) == 0.0; }, "collision-free");
  share_line(c, fmt::format("proactive ({}): min. clearance >= {} m in >= {:.0f} % of runs", p, a.min_clearance, 100 * a.clearance_share),
             all, a.clearance_share,
             [&](const BenchRun& r) {
               const auto v = run_value(r, "min_clearance_m");
               return !v || *v >= a.min_clearance;  // null: nobody came near
             },
             fmt::format("kept {} m", a.min_clearance));
  share_line(c, fmt::format("proactive ({}): task success 100 %", p), all, 1.0,
             [](const BenchRun& r) { return run_value(r, "success").value_or(0.0) == 1.0; }, "succeeded");
  share_line(c, fmt::format("proactive ({}): one avoid-resume cycle per encounter", p), all, 1.0,
             [&](const BenchRun& r) {
               const SuiteScenario* e = entry_of(c.suite, r.scenario);
               return e && run_value(r, "avoidance_episodes").value_or(0.0) <= e->encounters;
             },
             "within their scenario's encounters");
  share_line(c, fmt::format("proactive ({}): reaction margin >= {} s on head-on scenarios", p, a.min_reaction_margin),
             c.runs("proactive", p, [&](const BenchRun& r) { return c.flag(r, &SuiteScenario::head_on); }), 1.0,
             [&](const BenchRun& r) {
               const auto v = run_value(r, "reaction_margin_s");
               return v && *v >= a.min_reaction_margin;  // never avoiding a head-on walker fails
             },
             fmt::format("avoided >= {} s ahead", a.min_reaction_margin));
}

void disturbance_lines(Context& c, const std::string& p) {
  const Filter paper = [&](const BenchRun& r) { return c.flag(r, &SuiteScenario::disturbance); };
  const auto pro = c.runs("proactive", p, paper), conv = c.runs("conventional", p, paper), orca = c.runs("orca", p, paper);
  for (const auto& [key, label, unit] : {std::tuple{"mean_extra_travel_time_s", "extra travel time", " s"},
                                         std::tuple{"mean_path_deviation_m", "path deviation", " m"}}) {
    const auto mp = mean_of(pro, key), mc = mean_of(conv, key), mo = mean_of(orca, key);
    const std::string criterion =
        fmt::format("disturbance ({}): people's mean {} under proactive <= {} x conventional", p, label, c.a.conventional_ratio);
    if (!mp || !mc) {
      c.add(criterion, Verdict::kNotApplicable, fmt::format("proactive {}, conventional {}: runs missing", fmt_opt(mp, unit), fmt_opt(mc, unit)));
    } else {
      c.add(criterion, *mp <= c.a.conventional_ratio * *mc ? Verdict::kPass : Verdict::kFail,
            fmt::format("proactive {} vs conventional {} (ratio {}) over the paper's scenarios{}", fmt_opt(mp, unit),
                        fmt_opt(mc, unit), *mc > 0 ? fmt::format("{:.2f}", *mp / *mc) : std::string("-"),
                        failures_note(failed(pro) + failed(conv))));
    }
    const std::string vs_orca = fmt::format("disturbance ({}): people's mean {} under proactive < orca", p, label);
    if (!mp || !mo) {
      c.add(vs_orca, Verdict::kNotApplicable,
            orca.empty() ? std::string("no orca runs") : fmt::format("proactive {}, orca {}", fmt_opt(mp, unit), fmt_opt(mo, unit)));
    } else {
      c.add(vs_orca, *mp < *mo ? Verdict::kPass : Verdict::kFail,
            fmt::format("proactive {} vs orca {}{}", fmt_opt(mp, unit), fmt_opt(mo, unit), failures_note(failed(pro) + failed(orca))));
    }
  }
}

bool collided_or_blocked(const BenchRun& r) {
  return run_value(r, "collisions").value_or(0.0) > 0.0 || run_value(r, "people_blocked").value_or(0.0) > 0.0;
}

void non_yielding_line(Context& c, const std::string& p) {
  const Filter scripted = [&](const BenchRun& r) { return c.flag(r, &SuiteScenario::non_yielding) && r.ok; };
  const auto pro = c.runs("proactive", p, scripted), conv = c.runs("conventional", p, scripted);
  const std::string criterion =
      fmt::format("non-yielding person ({}): conventional collides or blocks, proactive does not", p);
  if (pro.empty() || conv.empty()) return c.add(criterion, Verdict::kNotApplicable, "runs missing");
  const auto count = [](const std::vector<const BenchRun*>& v) {
    return static_cast<int>(std::count_if(v.begin(), v.end(), [](const BenchRun* r) { return collided_or_blocked(*r); }));
  };
  const int np = count(pro), nc = count(conv);
  const bool pass = np == 0 && nc >= c.a.conventional_failure_share * static_cast<double>(conv.size());
  c.add(criterion, pass ? Verdict::kPass : Verdict::kFail,
        fmt::format("conventional collided or blocked in {} of {} runs (need >= {:.0f} %), proactive in {} of {}", nc,
                    conv.size(), 100 * c.a.conventional_failure_share, np, pro.size()));
}

void perception_line(Context& c) {
  const auto truth = c.runs("proactive", "truth"), full = c.runs("proactive", "full");
  const std::string criterion = fmt::format("proactive: full perception within {:.0f} % of truth", 100 * c.a.perception_tolerance);
  if (truth.empty() || full.empty()) return c.add(criterion, Verdict::kNotApplicable, "needs --perception truth,full");
  if (failed(full) == static_cast<int>(full.size())) {
    const BenchRun* any = full.front();
    return c.add(criterion, Verdict::kFail, fmt::format("every full-perception run failed, e.g.: {}", any->error));
  }
  struct Figure {
    const char* key;
    const char* label;
    double floor;
  };
  const Figure figures[] = {{"success", "success rate", 0.0},
                            {"collisions", "collisions per run", 0.0},
                            {"min_clearance_m", "min. clearance", c.a.tolerance_floor_m},
                            {"mean_extra_travel_time_s", "extra travel time", c.a.tolerance_floor_s},
                            {"mean_path_deviation_m", "path deviation", c.a.tolerance_floor_m},
                            {"reaction_margin_s", "reaction margin", c.a.tolerance_floor_s}};
  bool pass = failed(full) == 0;
  std::vector<std::string> parts;
  for (const Figure& f : figures) {
    const auto t = mean_of(truth, f.key), u = mean_of(full, f.key);
    if (!t && !u) continue;
    const bool ok = t && u && std::abs(*u - *t) <= std::max(f.floor, c.a.perception_tolerance * std::abs(*t));
    pass = pass && ok;
    parts.push_back(fmt::format("{} {} vs {}{}", f.label, fmt_opt(u), fmt_opt(t), ok ? "" : " (off)"));
  }
  c.add(criterion, pass ? Verdict::kPass : Verdict::kFail,
        fmt::format("full vs truth: {}{}", fmt::join(parts, "; "), failures_note(failed(full) + failed(truth))));
}

void speed_lines(Context& c, const std::vector<std::string>& modes) {
  for (const std::string& p : modes) {
    std::vector<double> medians;
    for (const BenchRun* r : c.runs("proactive", p))
      if (auto v = run_value(*r, "total_ms_median")) medians.push_back(*v);
    const std::string criterion = fmt::format("speed ({}): pipeline <= {} ms median per cycle", p, c.a.max_cycle_ms);
    if (medians.empty()) {
      c.add(criterion, Verdict::kNotApplicable, "no timed proactive runs");
      continue;
    }
    std::sort(medians.begin(), medians.end());
    const double median = medians[medians.size() / 2], worst = medians.back();
    c.add(criterion, median <= c.a.max_cycle_ms ? Verdict::kPass : Verdict::kFail,
          fmt::format("median of the runs' medians {:.2f} ms, slowest run {:.2f} ms (wall clock, shared machine)", median, worst));
  }
  const auto full = c.runs("proactive", "full", [](const BenchRun& r) { return r.ok; });
  const std::string criterion = fmt::format("speed: full perception at >= {}x real time", c.a.min_real_time_factor);
  if (full.empty()) return c.add(criterion, Verdict::kNotApplicable, "no successful full-perception runs");
  double lowest = full.front()->real_time_factor;
  for (const BenchRun* r : full) lowest = std::min(lowest, r->real_time_factor);
  c.add(criterion, lowest >= c.a.min_real_time_factor ? Verdict::kPass : Verdict::kFail,
        fmt::format("slowest run {:.1f}x (with --jobs runs sharing the machine)", lowest));
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kFail: return "FAIL";
    case Verdict::kNotApplicable: return "N/A";
  }
  return "N/A";
}

std::optional<double> run_value(const BenchRun& run, const std::string& key) {
  if (!run.ok) return std::nullopt;
  if (key == "real_time_factor") return run.real_time_factor;
  if (key == "total_ms_median") {
    if (run.stage_median_ms) return run.stage_median_ms->total;
    return std::nullopt;
  }
  if (key == "people_blocked") {
    double n = 0.0;
    if (run.metrics.contains("people"))
      for (const auto& person : run.metrics["people"])
        if (person.value("blocked", false)) n += 1.0;
    return n;
  }
  if (!run.metrics.contains(key)) return std::nullopt;
  const auto& v = run.metrics[key];
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

std::vector<AcceptanceLine> evaluate_acceptance(const Suite& suite, const BenchResult& result) {
  Context c{suite, result, suite.acceptance, {}};
  std::vector<std::string> modes;  // the proactive runs' perception modes, in bench order
  for (const BenchRun& r : result.runs)
    if (r.controller == "proactive" && std::find(modes.begin(), modes.end(), r.perception) == modes.end())
      modes.push_back(r.perception);
  if (modes.empty()) {
    c.add("proactive runs", Verdict::kNotApplicable, "the bench ran no proactive controller");
    return c.lines;
  }
  for (const std::string& p : modes) proactive_lines(c, p);
  for (const std::string& p : modes) disturbance_lines(c, p);
  for (const std::string& p : modes) non_yielding_line(c, p);
  perception_line(c);
  speed_lines(c, modes);
  return c.lines;
}

}  // namespace stepaside::eval
