#include "eval/perception_scorer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/statistics.hpp"
#include "eval/json_number.hpp"
#include "perception/assignment.hpp"

namespace stepaside::eval {

namespace {

double rms(const std::vector<double>& squares) {
  double sum = 0.0;
  for (double v : squares) sum += v;
  return squares.empty() ? std::nan("") : std::sqrt(sum / static_cast<double>(squares.size()));
}

}  // namespace

void PerceptionScorer::add(Time t, const perception::PosedCloud& cloud, const std::vector<std::int32_t>& labels,
                           const std::vector<PersonInFrame>& people, const perception::PerceptionFrame& out) {
  if (labels.size() != cloud.size() || out.detection.dynamic.size() != cloud.size())
    throw std::invalid_argument(fmt::format("perception scorer: {} points, {} labels, {} detection flags", cloud.size(),
                                            labels.size(), out.detection.dynamic.size()));
  if (t < c_.score_from) return;
  ++frames_;
  t_first_ = std::min(t_first_, t);
  t_last_ = std::max(t_last_, t);
  std::map<int, std::size_t> person_of_label;
  for (std::size_t k = 0; k < people.size(); ++k) person_of_label[people[k].id] = k;
  std::vector<int> points(people.size(), 0);  // in range, per person
  const float lo = static_cast<float>(c_.min_range), hi = static_cast<float>(c_.max_range);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float range = (cloud.points[i] - cloud.origins[i]).norm();
    if (!(range >= lo && range <= hi) || labels[i] < 0) continue;
    bool dynamic = false;
    if (labels[i] >= 1) {
      const auto it = person_of_label.find(labels[i]);
      if (it == person_of_label.end()) continue;
      ++points[it->second];
      if (!people[it->second].moving) continue;  // a standing person is static space
      dynamic = true;
    }
    const bool detected = out.detection.dynamic[i] != 0;
    tp_ += dynamic && detected;
    fp_ += !dynamic && detected;
    fn_ += dynamic && !detected;
  }

  // Pair the tracks seen this frame with the people in view (moving or not).
  std::vector<const perception::Track*> seen;
  for (const perception::Track& tr : out.tracks)
    if (tr.cluster >= 0) seen.push_back(&tr);
  std::vector<std::size_t> in_view;
  for (std::size_t k = 0; k < people.size(); ++k)
    if (points[k] >= c_.min_points_in_view) in_view.push_back(k);
  Eigen::MatrixXd cost(in_view.size(), seen.size());
  for (std::size_t a = 0; a < in_view.size(); ++a)
    for (std::size_t b = 0; b < seen.size(); ++b)
      cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
          (seen[b]->center.head<2>().cast<double>() - people[in_view[a]].position).norm();
  const std::vector<int> pair = perception::assign_min_cost(cost, c_.match_distance);
  std::vector<char> track_paired(seen.size(), 0);
  for (const PersonInFrame& p : people) {
    auto& history = persons_[p.id].velocities;
    history.emplace_back(t, p.velocity);
    while (history.size() > 1 && history[1].first <= t - c_.steady_window) history.pop_front();
  }
  for (std::size_t a = 0; a < in_view.size(); ++a) {
    const PersonInFrame& p = people[in_view[a]];
    PersonScore& s = persons_[p.id];
    if (pair[a] >= 0) track_paired[static_cast<std::size_t>(pair[a])] = 1;
    if (!p.moving) continue;
    ++s.frames_moving_in_view;
    if (std::isnan(s.first_moving_in_view)) s.first_moving_in_view = t;
    if (pair[a] < 0) continue;
    const perception::Track& tr = *seen[static_cast<std::size_t>(pair[a])];
    ++s.frames_paired;
    if (std::isnan(s.first_paired)) s.first_paired = t;
    if (s.last_track != 0 && s.last_track != tr.id) ++s.id_switches;
    s.last_track = tr.id;
    const double e2 = (tr.velocity() - p.velocity).squaredNorm();
    velocity_sq_all_.push_back(e2);
    s.velocity_sq_sum += e2;
    if (walking_steadily(p, s)) {
      velocity_sq_.push_back(e2);
      s.walking_velocity_sq_sum += e2;
      ++s.frames_walking_paired;
    }
    if (e2 > s.worst_velocity_error * s.worst_velocity_error) {
      s.worst_velocity_error = std::sqrt(e2);
      s.worst_velocity_error_t = t;
    }
  }
  // A track on a person too little seen to be in view is not false: nothing could pair it.
  // One beside a person in view that got another track is (a duplicate).
  for (std::size_t b = 0; b < seen.size(); ++b) {
    const Eigen::Vector2d at = seen[b]->center.head<2>().cast<double>();
    bool on_unseen_person = false;
    for (std::size_t k = 0; k < people.size(); ++k)
      on_unseen_person = on_unseen_person ||
                         (points[k] < c_.min_points_in_view && (at - people[k].position).norm() <= c_.match_distance);
    TrackScore& ts = tracks_[seen[b]->id];
    ++ts.frames_seen;
    ts.frames_paired += track_paired[b] || on_unseen_person;
  }
}

bool PerceptionScorer::walking_steadily(const PersonInFrame& p, const PersonScore& s) const {
  const double speed = p.velocity.norm();
  if (!(speed >= c_.walking_speed_min && speed <= c_.walking_speed_max)) return false;
  const auto& [then, v_then] = s.velocities.front();
  return then <= s.velocities.back().first - c_.steady_window + 1e-6 &&
         (p.velocity - v_then).norm() <= c_.steady_velocity_change;
}

int PerceptionScorer::false_tracks() const {
  int n = 0;
  for (const auto& [id, ts] : tracks_) n += 2 * ts.frames_paired < ts.frames_seen;
  return n;
}

nlohmann::json PerceptionScorer::summary() const {
  const double tp = static_cast<double>(tp_), fp = static_cast<double>(fp_), fn = static_cast<double>(fn_);
  int in_view = 0, paired = 0, switches = 0;
  double latency = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [id, s] : persons_) {
    in_view += s.frames_moving_in_view;
    paired += s.frames_paired;
    switches += s.id_switches;
    if (std::isnan(s.first_moving_in_view)) continue;
    // A person never paired counts with the whole time they were in view.
    const double l = std::isnan(s.first_paired) ? t_last_ - s.first_moving_in_view : s.first_paired - s.first_moving_in_view;
    latency = std::isnan(latency) ? l : std::max(latency, l);
  }
  const double minutes = frames_ > 0 ? (t_last_ - t_first_ + 0.1) / 60.0 : 0.0;
  return {{"precision", number_or_null(tp + fp > 0 ? tp / (tp + fp) : std::nan(""))},
          {"recall", number_or_null(tp + fn > 0 ? tp / (tp + fn) : std::nan(""))},
          {"iou", number_or_null(tp + fp + fn > 0 ? tp / (tp + fp + fn) : std::nan(""))},
          {"detection_rate", number_or_null(in_view > 0 ? static_cast<double>(paired) / in_view : std::nan(""))},
          {"false_tracks_per_min", number_or_null(minutes > 0 ? false_tracks() / minutes : std::nan(""))},
          {"id_switches", switches},
          {"velocity_rmse_mps", number_or_null(rms(velocity_sq_))},
          {"first_detection_latency_s", number_or_null(latency)},
          {"ms_per_frame_median", number_or_null(percentile(ms_, 0.5))},
          {"ms_per_frame_p99", number_or_null(percentile(ms_, 0.99))}};
}

nlohmann::json PerceptionScorer::details() const {
  nlohmann::json people = nlohmann::json::array();
  for (const auto& [id, s] : persons_) {
    const double walking_rmse =
        s.frames_walking_paired > 0 ? std::sqrt(s.walking_velocity_sq_sum / s.frames_walking_paired) : std::nan("");
    const double all_rmse = s.frames_paired > 0 ? std::sqrt(s.velocity_sq_sum / s.frames_paired) : std::nan("");
    people.push_back({{"id", id},
                      {"frames_moving_in_view", s.frames_moving_in_view},
                      {"frames_paired", s.frames_paired},
                      {"id_switches", s.id_switches},
                      {"first_moving_in_view_s", number_or_null(s.first_moving_in_view)},
                      {"first_paired_s", number_or_null(s.first_paired)},
                      {"frames_walking_paired", s.frames_walking_paired},
                      {"velocity_rmse_mps", number_or_null(walking_rmse)},
                      {"velocity_rmse_all_mps", number_or_null(all_rmse)},
                      {"worst_velocity_error_mps", s.worst_velocity_error},
                      {"worst_velocity_error_at_s", s.worst_velocity_error_t}});
  }
  return {{"frames_scored", frames_},
          {"points", {{"tp", tp_}, {"fp", fp_}, {"fn", fn_}}},
          {"velocity_pairs_walking", velocity_sq_.size()},
          {"velocity_pairs_all", velocity_sq_all_.size()},
          {"velocity_rmse_all_mps", number_or_null(rms(velocity_sq_all_))},
          {"confirmed_tracks", tracks_.size()},
          {"false_tracks", false_tracks()},
          {"people", people}};
}

}  // namespace stepaside::eval
