#pragma once
// Issue 7's acceptance criteria evaluated on a bench's runs (summary.md's "Acceptance"
// section): safety, task and behaviour of `proactive`, how much it disturbs people against
// `conventional` and `orca`, the non-yielding person, `full` against `truth` perception, speed.
// Each line says PASS, FAIL, or N/A (the bench did not make the runs it needs), with its numbers.

#include <optional>
#include <string>
#include <vector>

#include "eval/bench_suite.hpp"
#include "eval/suite.hpp"

namespace stepaside::eval {

enum class Verdict { kPass, kFail, kNotApplicable };
const char* to_string(Verdict v);  ///< "PASS", "FAIL", "N/A"

struct AcceptanceLine {
  std::string criterion;
  Verdict verdict = Verdict::kNotApplicable;
  std::string numbers;  ///< the figures behind the verdict, one line of text
};

/// A run's figure by name: a number or boolean of its metrics, or one of the bench's own
/// columns (`people_blocked`, `total_ms_median`, `real_time_factor`); empty when the run
/// failed or the figure is null.
std::optional<double> run_value(const BenchRun& run, const std::string& key);

std::vector<AcceptanceLine> evaluate_acceptance(const Suite& suite, const BenchResult& result);

}  // namespace stepaside::eval
