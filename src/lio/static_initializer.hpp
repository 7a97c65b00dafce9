#pragma once
// Initialisation from a short static period, as Point-LIO and FAST-LIO do: while the robot
// stands still the gyro reads its bias and the accelerometer reads gravity, which fixes roll and
// pitch (yaw is free and set to zero) and the accelerometer bias along gravity. A window in
// which the readings spread more than a standing robot's would (someone moved it, it started
// walking) is discarded and the wait starts over.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/pose.hpp"
#include "lio/imu_input.hpp"

namespace stepaside::lio {

struct StaticInitConfig {
  double duration = 0.5;
  double max_gyro_std = 0.02;
  double max_accel_std = 0.2;

  template <class V>
  void visit(V& v) {
    v("duration", duration, "length of the static period the filter initialises from, s");
    v("max_gyro_std", max_gyro_std, "a window whose gyro spreads more than this is not static, rad/s");
    v("max_accel_std", max_accel_std, "... or whose accelerometer spreads more than this, m/s^2");
  }
};

/// What a static period tells.
struct StaticInit {
  Time t = 0.0;                    ///< end of the static window
  Eigen::Quaterniond q_map_imu;    ///< roll and pitch from gravity, yaw zero
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< along gravity only (the rest is unobservable)
};

class StaticInitializer {
 public:
  explicit StaticInitializer(const StaticInitConfig& config = {}, double gravity = kStandardGravity)
      : config_(config), gravity_(gravity) {}

  /// Adds an accepted reading (saturated or not: a static robot saturates nothing). Returns the
  /// initialisation once the last `duration` seconds were static.
  std::optional<StaticInit> add(const ImuReading& reading);

 private:
  StaticInitConfig config_;
  double gravity_;
  std::vector<ImuSample> window_;
};

}  // namespace stepaside::lio
