#pragma once
// Runs a simulated scenario through an odometry, for the closed tests: the odometry is
// initialised at the true start pose and gets the sensor data period by period; the result is
// the position error at each frame end against the true base pose.

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "lio/odometry.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace stepaside::lio::testing {

struct SequenceResult {
  std::vector<double> errors;   ///< |p_est - p_true| of the base at each tracked frame end, m
  std::vector<double> yaw_errors;  ///< rad
  std::vector<double> times;       ///< frame ends, s
  std::vector<Eigen::Vector3d> angular_velocity;  ///< estimated, IMU frame, rad/s
  int diverged = 0;
  double rmse() const {
    double s = 0.0;
    for (double e : errors) s += e * e;
    return errors.empty() ? INFINITY : std::sqrt(s / errors.size());
  }
};

inline Pose3 truth_at(const std::vector<StampedPose>& truth, Time t) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const StampedPose& p, Time v) { return p.t < v; });
  if (it == truth.begin()) return it->pose;
  if (it == truth.end()) return truth.back().pose;
  const auto& a = *(it - 1);
  return Pose3::interpolate(a.pose, it->pose, (t - a.t) / (it->t - a.t));
}

inline SequenceResult run_sequence(const sim::Scenario& sc, Odometry& odom,
                                   const std::function<Command(const sim::SensorData&)>& controller) {
  sim::Simulator sim(sc);
  std::vector<StampedPose> truth{{0.0, sim.truth().T_world_base}};
  odom.initialize(sim.truth().T_world_base, 0.0);
  SequenceResult result;
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller(data);
    truth.insert(truth.end(), data.truth_poses.begin(), data.truth_poses.end());
    for (const auto& s : data.imu) odom.push_imu(s);
    for (const auto& f : data.lidar_frames) {
      const OdometryFrame out = odom.push_frame(f);
      if (out.health == OdometryHealth::kDiverged) ++result.diverged;
      const Pose3 T = truth_at(truth, out.stamp);
      result.errors.push_back((out.T_map_base.t - T.t).norm());
      result.yaw_errors.push_back(std::abs(wrap_angle(out.T_map_base.yaw() - T.yaw())));
      result.times.push_back(out.stamp);
      result.angular_velocity.push_back(out.angular_velocity);
    }
  }
  return result;
}

inline sim::Scenario load(const std::string& name) {
  return sim::load_scenario(std::filesystem::path(STEPASIDE_SOURCE_DIR) / "scenarios" / name);
}

}  // namespace stepaside::lio::testing
