#include "pipeline/truth_perception.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include "perception/posed_cloud.hpp"

namespace stepaside::pipeline {

TruthPerception::TruthPerception(const lio::ExtrinsicsConfig& extrinsics, double reach)
    : T_base_lidar_(extrinsics.T_base_lidar()), reach_(reach) {}

bool TruthPerception::push_points(const PointFrame& frame) {
  if (!std::isfinite(frame.stamp)) return false;
  pending_frame_ = frame;
  return true;
}

bool TruthPerception::push_odometry(const OdometrySample& o) {
  const bool finite = std::isfinite(o.t) && o.T_map_base.t.allFinite() && o.T_map_base.q.coeffs().allFinite() &&
                      std::isfinite(o.velocity.vx) && std::isfinite(o.velocity.vy) && std::isfinite(o.velocity.wz);
  if (!finite || (!trajectory_.empty() && o.t <= trajectory_.back().t)) return false;
  trajectory_.push_back({o.t, o.T_map_base});
  while (trajectory_.size() > 2 && trajectory_.front().t < o.t - 1.0) trajectory_.pop_front();
  velocity_ = o.velocity;
  return true;
}

bool TruthPerception::push_people(Time t, std::span<const ObservedPerson> people) {
  if (!std::isfinite(t)) return false;
  for (const ObservedPerson& p : people)
    if (p.position.allFinite()) people_.push_back({t, p});
  return true;
}

std::vector<PersonObservation> TruthPerception::take_people() { return std::exchange(people_, {}); }

void TruthPerception::update(Time) {
  // A frame waits for the first pose; once placed, its points stay the static obstacles until
  // the next frame arrives.
  if (!pending_frame_ || trajectory_.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  static_points_.clear();
  dynamic_points_.clear();
  const std::vector<StampedPose> trajectory(trajectory_.begin(), trajectory_.end());
  for (const LidarPoint& pt : pending_frame_->points) {
    if (pt.label < kLabelStatic) continue;  // no ground truth: neither
    const Eigen::Vector3d p_lidar(pt.x, pt.y, pt.z);
    if (!p_lidar.allFinite() || p_lidar.norm() > reach_) continue;
    const Pose3 T_map_lidar = perception::pose_at(trajectory, pending_frame_->stamp + pt.dt) * T_base_lidar_;
    (pt.label == kLabelStatic ? static_points_ : dynamic_points_).push_back(T_map_lidar * p_lidar);
  }
  pending_frame_.reset();
  perception_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace stepaside::pipeline
