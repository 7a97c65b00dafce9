#include "eval/run_metrics.hpp"

#include <fmt/format.h>

#include "core/segment.hpp"
#include "eval/json_number.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stepaside::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();



std::vector<Eigen::Vector2d> path_of(const std::vector<TraceSample>& trace, std::size_t person) {
  std::vector<Eigen::Vector2d> path;
  for (const TraceSample& s : trace)
    if (s.people[person].present) path.push_back(s.people[person].position);
  return path;
}

// From the first time the person walks at `cruise` speed (so the start from rest does not
// count) until they arrive.
double lowest_walking_speed(const std::vector<TraceSample>& trace, std::size_t person, double cruise) {
  double lowest = kInf;
  bool cruising = false;
  for (const TraceSample& s : trace) {
    const PersonSample& p = s.people[person];
    cruising = cruising || (p.walking && p.speed >= cruise);
    if (cruising && p.walking) lowest = std::min(lowest, p.speed);
  }
  return lowest;
}

std::optional<Time> arrival_of(const std::vector<PersonOutcome>& outcomes, std::int32_t id) {
  for (const PersonOutcome& o : outcomes)
    if (o.id == id) return o.arrival_time;
  return std::nullopt;
}

struct Summary {
  double sum = 0.0, max = -kInf;
  int n = 0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    sum += v;
    max = std::max(max, v);
    ++n;
  }
  nlohmann::json mean() const { return n ? nlohmann::json(sum / n) : nlohmann::json(); }
  nlohmann::json worst() const { return n ? nlohmann::json(max) : nlohmann::json(); }
};

void check_people_match(const RunTraces& tr) {
  if (tr.run.empty()) throw std::invalid_argument("metrics: the run trace is empty");
  const std::size_t n = tr.run.front().people.size();
  const auto same = [&](const std::vector<TraceSample>& trace, const char* which) {
    for (const TraceSample& s : trace)
      if (s.people.size() != n)
        throw std::invalid_argument(fmt::format("metrics: the {} trace has {} people at t={} (expected {})",
                                                which, s.people.size(), s.t, n));
  };
  same(tr.run, "run");
  same(tr.counterfactual, "counterfactual");
}

nlohmann::json behaviour_metrics(const RunTraces& tr, Time t_end) {
  using behavior::State;
  double yielding = 0.0;
  int switches = 0, avoidances = 0;
  std::optional<double> first_margin;
  double lowest_margin = kInf;
  for (std::size_t i = 0; i < tr.transitions.size(); ++i) {
    const behavior::Transition& tr_i = tr.transitions[i];
    if (tr_i.reason.rfind("new task", 0) != 0) ++switches;
    if (tr_i.to == State::kAvoiding) {
      ++avoidances;
      if (tr_i.time_to_conflict) {
        if (!first_margin) first_margin = *tr_i.time_to_conflict;
        lowest_margin = std::min(lowest_margin, *tr_i.time_to_conflict);
      }
    }
    if (tr_i.to == State::kAvoiding || tr_i.to == State::kResuming) {
      const Time until = i + 1 < tr.transitions.size() ? tr.transitions[i + 1].t : t_end;
      yielding += std::max(0.0, std::min(until, t_end) - tr_i.t);
    }
  }
  return {{"time_yielding_s", yielding},
          {"behaviour_switches", switches},
          {"avoidance_episodes", avoidances},
          {"reaction_margin_s", number_or_null(first_margin)},
          {"lowest_reaction_margin_s", number_or_null(lowest_margin)}};
}

nlohmann::json task_metrics(const RunTraces& tr, const MetricsConfig& c) {
  const Pose2& end = tr.run.back().robot;
  const Pose2& goal = tr.task.goal;
  if (tr.task.kind == Task::Kind::kStay) {
    const double position_error = (end.t - goal.t).norm();
    const double yaw_error_deg = std::abs(wrap_angle(end.yaw - goal.yaw)) * 180.0 / M_PI;
    return {{"task", "stay"},
            {"success", position_error <= c.home_position_tolerance && yaw_error_deg <= c.home_yaw_tolerance_deg},
            {"return_to_home_error_m", position_error},
            {"return_to_home_yaw_error_deg", yaw_error_deg}};
  }
  std::optional<double> reached;
  for (const TraceSample& s : tr.run)
    if ((s.robot.t - goal.t).norm() <= c.goal_tolerance) {
      reached = s.t - tr.run.front().t;
      break;
    }
  return {{"task", "go_to"},
          {"success", reached.has_value()},
          {"time_to_goal_s", number_or_null(reached)},
          {"final_goal_distance_m", (end.t - goal.t).norm()}};
}

}  // namespace

double path_deviation(const std::vector<Eigen::Vector2d>& path, const std::vector<Eigen::Vector2d>& reference) {
  if (path.empty()) return 0.0;
  if (reference.empty()) return kInf;
  double worst = 0.0;
  for (const Eigen::Vector2d& p : path) {
    double d = (p - reference.front()).norm();
    for (std::size_t i = 1; i < reference.size(); ++i)
      d = std::min(d, distance_to_segment(p, reference[i - 1], reference[i]));
    worst = std::max(worst, d);
  }
  return worst;
}

nlohmann::json compute_metrics(const RunTraces& tr, const MetricsConfig& c) {
  check_people_match(tr);
  const std::size_t n_people = tr.run.front().people.size();
  const bool have_cf = !tr.counterfactual.empty();
  if (have_cf && tr.counterfactual.front().people.size() != n_people)
    throw std::invalid_argument("metrics: the counterfactual run has other people than the run");

  double min_clearance = kInf, min_static_clearance = kInf, personal = 0.0, social = 0.0;
  for (std::size_t k = 0; k < tr.run.size(); ++k) {
    const TraceSample& s = tr.run[k];
    min_static_clearance = std::min(min_static_clearance, s.static_clearance);
    double nearest = kInf;
    for (const PersonSample& p : s.people)
      if (p.present) nearest = std::min(nearest, p.clearance);
    min_clearance = std::min(min_clearance, nearest);
    const double dt = k > 0 ? s.t - tr.run[k - 1].t : 0.0;
    if (nearest < c.personal_space) personal += dt;
    if (nearest < c.social_space) social += dt;
  }

  nlohmann::json people = nlohmann::json::array();
  Summary extra_time, deviation, lowest_speed;
  for (std::size_t i = 0; i < n_people; ++i) {
    const std::int32_t id = tr.run.front().people[i].id;
    const double lowest = lowest_walking_speed(tr.run, i, c.cruise_speed);
    nlohmann::json j{{"id", id}, {"lowest_speed_mps", number_or_null(lowest)}};
    lowest_speed.add(lowest);
    if (have_cf) {
      const double dev = path_deviation(path_of(tr.run, i), path_of(tr.counterfactual, i));
      j["path_deviation_m"] = number_or_null(dev);
      j["counterfactual_lowest_speed_mps"] = number_or_null(lowest_walking_speed(tr.counterfactual, i, c.cruise_speed));
      deviation.add(dev);
      const auto a = arrival_of(tr.run_outcomes, id), a_cf = arrival_of(tr.counterfactual_outcomes, id);
      // A person who never arrived although they would have without the robot was blocked.
      j["blocked"] = !a && a_cf.has_value();
      if (a && a_cf) {
        j["extra_travel_time_s"] = *a - *a_cf;
        extra_time.add(*a - *a_cf);
      } else {
        j["extra_travel_time_s"] = nullptr;
      }
    }
    people.push_back(std::move(j));
  }

  nlohmann::json m{{"collisions", tr.collisions},
                   {"min_clearance_m", number_or_null(min_clearance)},
                   {"min_static_clearance_m", number_or_null(min_static_clearance)},
                   {"time_in_personal_space_s", personal},
                   {"time_in_social_space_s", social},
                   {"mean_extra_travel_time_s", extra_time.mean()},
                   {"max_extra_travel_time_s", extra_time.worst()},
                   {"mean_path_deviation_m", deviation.mean()},
                   {"max_path_deviation_m", deviation.worst()},
                   {"mean_lowest_speed_mps", lowest_speed.mean()},
                   {"people", people}};
  m.update(task_metrics(tr, c));
  m.update(behaviour_metrics(tr, tr.run.back().t));
  return m;
}

}  // namespace stepaside::eval
