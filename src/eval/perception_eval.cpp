#include "eval/perception_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "core/cpu_time.hpp"
#include "core/statistics.hpp"
#include "eval/json_number.hpp"
#include "eval/perception_report.hpp"
#include "eval/perception_scorer.hpp"
#include "eval/sim_run.hpp"
#include "lio/make_odometry.hpp"
#include "sim/simulator.hpp"

namespace stepaside::eval {

std::vector<std::string> pose_source_names() { return {"truth", "pointwise", "frame"}; }

namespace {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  out << j.dump(2) << "\n";
}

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
  PerceptionScorer scorer(config);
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
                          p.velocity.norm() > config.moving_speed});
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
