#include "pipeline/full_perception.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "lio/make_odometry.hpp"

namespace stepaside::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

FullPerception::FullPerception(const PipelineConfig& config, double reach)
    : odometry_(lio::make_odometry(config.lio)),
      step_(perception::PerceptionConfig{config.detector, config.tracking}),
      T_base_imu_(config.lio.extrinsics.T_imu_base().inverse()),
      reach_(reach),
      min_height_(config.costmap.min_obstacle_height),
      max_height_(config.costmap.max_obstacle_height) {}

bool FullPerception::push_imu(const ImuSample& s) {
  if (!std::isfinite(s.stamp) || !s.gyro.allFinite() || !s.accel.allFinite() || s.stamp <= newest_imu_) {
    ++counters_.imu_rejected;
    return false;
  }
  newest_imu_ = s.stamp;
  imu_.push_back(s);
  return true;
}

bool FullPerception::push_points(const PointFrame& frame) {
  if (!std::isfinite(frame.stamp) || frame.stamp <= newest_frame_) {
    ++counters_.frames_rejected;
    return false;
  }
  newest_frame_ = frame.stamp;
  frames_.push_back(frame);
  return true;
}

std::vector<std::pair<std::string, std::uint64_t>> FullPerception::input_counts() const {
  const lio::OdometryCounters& o = odometry_->counters();
  return {{"imu_rejected", counters_.imu_rejected},
          {"frames_rejected", counters_.frames_rejected},
          {"frames_initializing", counters_.frames_initializing},
          {"frames_diverged", counters_.frames_diverged},
          {"frames_not_perceived", counters_.frames_not_perceived},
          {"initial_pose_rejected", counters_.initial_pose_rejected},
          {"odometry.imu_nonfinite", o.imu_nonfinite},
          {"odometry.imu_out_of_order", o.imu_out_of_order},
          {"odometry.imu_gaps", o.imu_gaps},
          {"odometry.imu_saturated_axes", o.imu_saturated_axes},
          {"odometry.points_nonfinite", o.points_nonfinite},
          {"odometry.points_blind", o.points_blind},
          {"odometry.points_late", o.points_late},
          {"odometry.frames_before_init", o.frames_before_init},
          {"odometry.rejected_updates", o.rejected_updates},
          {"odometry.divergences", o.divergences}};
}

void FullPerception::set_initial_pose(const Pose3& T_map_base, Time t) {
  if (!std::isfinite(t) || !T_map_base.t.allFinite() || !T_map_base.q.coeffs().allFinite()) {
    ++counters_.initial_pose_rejected;
    return;
  }
  odometry_->initialize(T_map_base, t);
}

std::vector<PersonObservation> FullPerception::take_people() { return std::exchange(people_, {}); }

void FullPerception::update(Time) {
  odometry_ms_ = perception_ms_ = 0.0;
  while (!frames_.empty()) {
    // The time of the frame's last point: the odometry wants the IMU up to it before the frame.
    const Time end = frames_.front().stamp + static_cast<double>(last_point_dt(frames_.front()));
    // Wait for the IMU to reach the frame's end, unless a newer frame says it will not.
    if (newest_imu_ < end && frames_.size() < 2) break;
    const PointFrame frame = std::move(frames_.front());
    frames_.pop_front();
    process_frame(frame, end);
  }
}

void FullPerception::process_frame(const PointFrame& frame, Time end) {
  const auto start = Clock::now();
  while (!imu_.empty() && imu_.front().stamp <= end) {
    odometry_->push_imu(imu_.front());
    imu_.pop_front();
  }
  const lio::OdometryFrame odometry = odometry_->push_frame(frame);
  odometry_ms_ += ms_since(start);
  switch (odometry.health) {
    case lio::OdometryHealth::kInitializing:
      ++counters_.frames_initializing;
      stop_reason_ = fmt::format("odometry initialising: {}", odometry.health_message);
      return;
    case lio::OdometryHealth::kDiverged:
      // The filter restarted at its last healthy pose; this frame's points are not trusted.
      ++counters_.frames_diverged;
      stop_reason_ = fmt::format("odometry diverged: {}", odometry.health_message);
      return;
    case lio::OdometryHealth::kTracking:
      stop_reason_.clear();
      break;
  }
  take_odometry(odometry);
  const auto perceive_start = Clock::now();
  perceive(frame, odometry);
  perception_ms_ += ms_since(perceive_start);
}

void FullPerception::take_odometry(const lio::OdometryFrame& f) {
  for (const StampedPose& s : f.trajectory)
    if (trajectory_.empty() || s.t > trajectory_.back().t) trajectory_.push_back(s);
  if (trajectory_.empty() || f.stamp > trajectory_.back().t) trajectory_.push_back({f.stamp, f.T_map_base});
  while (trajectory_.size() > 2 && trajectory_.front().t < trajectory_.back().t - 1.0) trajectory_.pop_front();

  // The odometry estimates the IMU's velocity; the base's is that plus the lever arm's
  // rotation: v_base = R_map_base^T v_imu + w x (p_base - p_imu), in the base frame.
  const Eigen::Vector3d w = T_base_imu_.q * f.angular_velocity;
  const Eigen::Vector3d v = f.T_map_base.q.conjugate() * f.velocity + w.cross(-T_base_imu_.t);
  velocity_ = {v.x(), v.y(), w.z()};
}

void FullPerception::perceive(const PointFrame& frame, const lio::OdometryFrame& f) {
  const perception::PosedCloud cloud{f.points, f.origins};
  const perception::PerceptionFrame out = step_.process(f.stamp, cloud);
  if (!out.accepted) {
    ++counters_.frames_not_perceived;
    return;
  }
  // A person is observed where the track's cluster is centred, at the mean time of the
  // cluster's points: the MID360 sweeps a person over the whole 0.1 s frame, so its points
  // are on average half a frame older than the frame's end.
  for (const perception::Track& track : out.tracks) {
    if (track.cluster < 0) continue;
    const perception::Cluster& cluster = out.detection.objects[static_cast<std::size_t>(track.cluster)];
    double dt_sum = 0.0;
    for (const std::int32_t i : cluster.points) dt_sum += frame.points[f.source_index[static_cast<std::size_t>(i)]].dt;
    const Time t = cluster.points.empty() ? f.stamp : frame.stamp + dt_sum / static_cast<double>(cluster.points.size());
    people_.push_back({t, {track.id, track.center.head<2>().cast<double>()}});
  }
  // The static obstacles: what is not dynamic, within the robot's height band and reach.
  static_points_.clear();
  dynamic_points_.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if ((p - cloud.origins[i]).norm() > reach_) continue;
    if (out.detection.dynamic[i]) dynamic_points_.push_back(p.cast<double>());
    else if (p.z() >= min_height_ && p.z() <= max_height_) static_points_.push_back(p.cast<double>());
  }
}

}  // namespace stepaside::pipeline
