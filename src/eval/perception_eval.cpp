#include "eval/perception_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <stdexcept>

#include "core/cpu_time.hpp"
#include "core/statistics.hpp"
#include "eval/perception_report.hpp"
#include "eval/sim_run.hpp"
#include "lio/make_odometry.hpp"
#include "perception/assignment.hpp"
#include "sim/simulator.hpp"

namespace stepaside::eval {

std::vector<std::string> pose_source_names() { return {"truth", "pointwise", "frame"}; }

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  out << j.dump(2) << "\n";
}

struct PersonScore {
  int last_track = 0;
  int id_switches = 0;
  double first_moving_in_view = std::numeric_limits<double>::quiet_NaN();
  double first_paired = std::numeric_limits<double>::quiet_NaN();
  int frames_moving_in_view = 0, frames_paired = 0, frames_walking_paired = 0;
  double velocity_sq_sum = 0.0, worst_velocity_error = 0.0, worst_velocity_error_t = 0.0;
  double walking_velocity_sq_sum = 0.0;
  std::deque<std::pair<double, Eigen::Vector2d>> velocities;  ///< true, over the steady window
};

struct TrackScore {
  int frames_seen = 0, frames_paired = 0;
};

// One person as the scorer sees them in a frame.
struct PersonInFrame {
  int id = 0;
  Eigen::Vector2d position, velocity;
  bool moving = false;
  int points = 0;
};

class Scorer {
 public:
  explicit Scorer(const PerceptionEvalConfig& c) : c_(c) {}

  /// Scores one frame. `labels` per cloud point; `people` at the frame's middle.
  void add(Time t, const perception::PosedCloud& cloud, const std::vector<std::int32_t>& labels,
           std::vector<PersonInFrame> people, const perception::PerceptionFrame& out) {
    if (t < c_.score_from) return;
    ++frames_;
    t_first_ = std::min(t_first_, t);
    t_last_ = std::max(t_last_, t);
    std::map<int, std::size_t> person_of_label;
    for (std::size_t k = 0; k < people.size(); ++k) person_of_label[people[k].id] = k;
    const float lo = static_cast<float>(c_.min_range), hi = static_cast<float>(c_.max_range);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const float range = (cloud.points[i] - cloud.origins[i]).norm();
      if (!(range >= lo && range <= hi) || labels[i] < 0) continue;
      bool dynamic = false;
      if (labels[i] >= 1) {
        const auto it = person_of_label.find(labels[i]);
        if (it == person_of_label.end()) continue;
        ++people[it->second].points;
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
    std::vector<const PersonInFrame*> in_view;
    for (const PersonInFrame& p : people)
      if (p.points >= c_.min_points_in_view) in_view.push_back(&p);
    Eigen::MatrixXd cost(in_view.size(), seen.size());
    for (std::size_t a = 0; a < in_view.size(); ++a)
      for (std::size_t b = 0; b < seen.size(); ++b)
        cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
            (seen[b]->center.head<2>().cast<double>() - in_view[a]->position).norm();
    const std::vector<int> pair = perception::assign_min_cost(cost, c_.match_distance);
    std::vector<char> track_paired(seen.size(), 0);
    for (const PersonInFrame& p : people) {
      auto& history = persons_[p.id].velocities;
      history.emplace_back(t, p.velocity);
      while (history.size() > 1 && history[1].first <= t - c_.steady_window) history.pop_front();
    }
    for (std::size_t a = 0; a < in_view.size(); ++a) {
      const PersonInFrame& p = *in_view[a];
      PersonScore& s = persons_[p.id];
      if (pair[a] >= 0) track_paired[pair[a]] = 1;
      if (!p.moving) continue;
      ++s.frames_moving_in_view;
      if (std::isnan(s.first_moving_in_view)) s.first_moving_in_view = t;
      if (pair[a] < 0) continue;
      const perception::Track& tr = *seen[pair[a]];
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
      const bool on_unseen_person = std::any_of(people.begin(), people.end(), [&](const PersonInFrame& p) {
        return p.points < c_.min_points_in_view && (at - p.position).norm() <= c_.match_distance;
      });
      TrackScore& ts = tracks_[seen[b]->id];
      ++ts.frames_seen;
      ts.frames_paired += track_paired[b] || on_unseen_person;
    }
  }

  void add_time(double ms) { ms_.push_back(ms); }

  /// Whether the person walks at a walking speed and has for the whole steady window (the
  /// history must reach back that far: a person who just appeared is not yet known to).
  bool walking_steadily(const PersonInFrame& p, const PersonScore& s) const {
    const double speed = p.velocity.norm();
    if (!(speed >= c_.walking_speed_min && speed <= c_.walking_speed_max)) return false;
    const auto& [then, v_then] = s.velocities.front();
    return then <= s.velocities.back().first - c_.steady_window + 1e-6 &&
           (p.velocity - v_then).norm() <= c_.steady_velocity_change;
  }

  static double rms(const std::vector<double>& squares) {
    double sum = 0.0;
    for (double v : squares) sum += v;
    return squares.empty() ? std::nan("") : std::sqrt(sum / static_cast<double>(squares.size()));
  }

  nlohmann::json summary() const {
    const double tp = static_cast<double>(tp_), fp = static_cast<double>(fp_), fn = static_cast<double>(fn_);
    int in_view = 0, paired = 0, switches = 0, false_tracks = 0;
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
    for (const auto& [id, ts] : tracks_) false_tracks += 2 * ts.frames_paired < ts.frames_seen;
    const double minutes = frames_ > 0 ? (t_last_ - t_first_ + 0.1) / 60.0 : 0.0;
    return {{"precision", number_or_null(tp + fp > 0 ? tp / (tp + fp) : std::nan(""))},
            {"recall", number_or_null(tp + fn > 0 ? tp / (tp + fn) : std::nan(""))},
            {"iou", number_or_null(tp + fp + fn > 0 ? tp / (tp + fp + fn) : std::nan(""))},
            {"detection_rate", number_or_null(in_view > 0 ? static_cast<double>(paired) / in_view : std::nan(""))},
            {"false_tracks_per_min", number_or_null(minutes > 0 ? false_tracks / minutes : std::nan(""))},
            {"id_switches", switches},
            {"velocity_rmse_mps", number_or_null(rms(velocity_sq_))},
            {"first_detection_latency_s", number_or_null(latency)},
            {"ms_per_frame_median", number_or_null(percentile(ms_, 0.5))},
            {"ms_per_frame_p99", number_or_null(percentile(ms_, 0.99))}};
  }

  nlohmann::json details() const {
    nlohmann::json people = nlohmann::json::array();
    for (const auto& [id, s] : persons_)
      people.push_back({{"id", id},
                        {"frames_moving_in_view", s.frames_moving_in_view},
                        {"frames_paired", s.frames_paired},
                        {"id_switches", s.id_switches},
                        {"first_moving_in_view_s", number_or_null(s.first_moving_in_view)},
                        {"first_paired_s", number_or_null(s.first_paired)},
                        {"frames_walking_paired", s.frames_walking_paired},
                        {"velocity_rmse_mps", number_or_null(s.frames_walking_paired > 0 ? std::sqrt(s.walking_velocity_sq_sum / s.frames_walking_paired) : std::nan(""))},
                        {"velocity_rmse_all_mps", number_or_null(s.frames_paired > 0 ? std::sqrt(s.velocity_sq_sum / s.frames_paired) : std::nan(""))},
                        {"worst_velocity_error_mps", s.worst_velocity_error},
                        {"worst_velocity_error_at_s", s.worst_velocity_error_t}});
    int false_tracks = 0;
    for (const auto& [id, ts] : tracks_) false_tracks += 2 * ts.frames_paired < ts.frames_seen;
    return {{"frames_scored", frames_},
            {"points", {{"tp", tp_}, {"fp", fp_}, {"fn", fn_}}},
            {"velocity_pairs_walking", velocity_sq_.size()},
            {"velocity_pairs_all", velocity_sq_all_.size()},
            {"velocity_rmse_all_mps", number_or_null(rms(velocity_sq_all_))},
            {"confirmed_tracks", tracks_.size()},
            {"false_tracks", false_tracks},
            {"people", people}};
  }

 private:
  PerceptionEvalConfig c_;
  long tp_ = 0, fp_ = 0, fn_ = 0;
  int frames_ = 0;
  double t_first_ = std::numeric_limits<double>::infinity(), t_last_ = -std::numeric_limits<double>::infinity();
  std::map<int, PersonScore> persons_;
  std::map<int, TrackScore> tracks_;
  std::vector<double> velocity_sq_, velocity_sq_all_, ms_;  ///< squared errors: walking, all
};

}  // namespace

PerceptionEvalResult run_perception_eval(const sim::Scenario& scenario, const std::string& pose_source,
                                         const std::filesystem::path& out_dir,
                                         const perception::PerceptionConfig& perception,
                                         const PerceptionEvalConfig& config) {
  const auto names = pose_source_names();
  if (std::find(names.begin(), names.end(), pose_source) == names.end())
    throw std::invalid_argument(
        fmt::format("unknown pose source '{}' (available: {})", pose_source, fmt::join(names, ", ")));
  sim::Simulator sim(scenario);
  const std::unique_ptr<sim::Controller> controller = make_controller(scenario.controller, scenario);
  perception::PerceptionStep step(perception);
  std::unique_ptr<lio::Odometry> odometry;
  if (pose_source != "truth") {
    lio::LioConfig lio_config;
    lio_config.odometry = pose_source;
    odometry = lio::make_odometry(lio_config);
  }
  const Pose3 T_base_lidar = sim.T_base_lidar();
  Scorer scorer(config);
  PerceptionReport report(scenario, pose_source, config.snapshots);
  std::vector<StampedPose> trajectory = {{0.0, Pose3::from_pose2(scenario.robot.start)}};
  long frames_without_pose = 0;
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller->step(data);
    trajectory.erase(trajectory.begin(), trajectory.end() - 1);
    trajectory.insert(trajectory.end(), data.truth_poses.begin(), data.truth_poses.end());
    if (odometry) {
      if (!odometry->initialized() && !data.truth_poses.empty())
        odometry->initialize(data.truth_poses.front().pose, data.truth_poses.front().t);
      for (const ImuSample& s : data.imu) odometry->push_imu(s);
    }
    for (const PointFrame& frame : data.lidar_frames) {
      perception::PosedCloud cloud;
      std::vector<std::int32_t> labels;
      if (odometry) {
        lio::OdometryFrame f = odometry->push_frame(frame);
        if (f.health == lio::OdometryHealth::kInitializing) {
          ++frames_without_pose;
          continue;
        }
        cloud.points = std::move(f.points);
        cloud.origins = std::move(f.origins);
        labels = std::move(f.labels);
      } else {
        cloud = perception::place_in_world(frame, [&](Time t) { return perception::pose_at(trajectory, t) * T_base_lidar; });
        labels.reserve(frame.points.size());
        for (const LidarPoint& p : frame.points) labels.push_back(p.label);
      }
      const double start = 1e3 * thread_cpu_seconds();
      const perception::PerceptionFrame out = step.process(frame.stamp, cloud);
      const double ms = 1e3 * thread_cpu_seconds() - start;
      if (!out.accepted) continue;
      // The truth is given at the period's end; carry people back to the frame's middle.
      const double mid = frame.stamp + (frame.points.empty() ? 0.0 : 0.5 * frame.points.back().dt);
      std::vector<PersonInFrame> people;
      for (const sim::PersonState& p : data.truth.people) {
        if (!p.present) continue;
        people.push_back({p.id, p.position - (data.time - mid) * p.velocity, p.velocity,
                          p.velocity.norm() > config.moving_speed, 0});
      }
      if (frame.stamp >= config.score_from) scorer.add_time(ms);
      scorer.add(frame.stamp, cloud, labels, people, out);
      report.add(frame.stamp, data.truth, cloud, labels, out, config.moving_speed);
    }
  }

  PerceptionEvalResult r;
  r.summary = scorer.summary();
  r.details = scorer.details();
  r.details["scenario"] = scenario.name;
  r.details["pose_source"] = pose_source;
  r.details["frames_without_pose"] = frames_without_pose;
  r.details["rejected_frames"] = step.rejected_frames();
  r.summary_path = out_dir / "perception.json";
  r.report_path = out_dir / "report.html";
  write_json(r.summary_path, r.summary);
  report.write(r.report_path, r.summary, r.details);
  return r;
}

PerceptionEvalResult run_kitti_perception_eval(const std::vector<perception::PosedScan>& scans, const std::filesystem::path& out_dir,
                                               const perception::PerceptionConfig& perception) {
  constexpr double kPeriod = 0.1;  // s, KITTI's Velodyne
  perception::PerceptionStep step(perception);
  std::vector<double> ms, dynamic;
  std::map<int, int> confirmed;  // track id -> frames
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const perception::PosedScan& s = scans[k];
    perception::PosedCloud cloud;
    cloud.points.reserve(s.points.size());
    const Eigen::Matrix3f R = s.T_world_sensor.rotation().cast<float>();
    const Eigen::Vector3f origin = s.T_world_sensor.t.cast<float>();
    for (const Eigen::Vector3f& p : s.points) cloud.points.push_back(R * p + origin);
    cloud.origins.assign(cloud.points.size(), origin);
    const double start = 1e3 * thread_cpu_seconds();
    const perception::PerceptionFrame out = step.process(kPeriod * static_cast<double>(k), cloud);
    ms.push_back(1e3 * thread_cpu_seconds() - start);
    dynamic.push_back(static_cast<double>(std::count(out.detection.dynamic.begin(), out.detection.dynamic.end(), 1)));
    for (const perception::Track& t : out.tracks) ++confirmed[t.id];
  }
  PerceptionEvalResult r;
  const double minutes = kPeriod * static_cast<double>(scans.size()) / 60.0;
  double dyn_sum = 0.0;
  for (double d : dynamic) dyn_sum += d;
  r.summary = {{"false_tracks_per_min", number_or_null(minutes > 0 ? static_cast<double>(confirmed.size()) / minutes : std::nan(""))},
               {"dynamic_points_per_scan", number_or_null(dynamic.empty() ? std::nan("") : dyn_sum / static_cast<double>(dynamic.size()))},
               {"ms_per_frame_median", number_or_null(percentile(ms, 0.5))},
               {"ms_per_frame_p99", number_or_null(percentile(ms, 0.99))}};
  r.details = {{"scans", scans.size()},
               {"confirmed_tracks", confirmed.size()},
               {"dynamic_points", dynamic},
               {"ms_per_frame", ms}};
  r.summary_path = out_dir / "perception.json";
  write_json(r.summary_path, r.summary);
  return r;
}

}  // namespace stepaside::eval
