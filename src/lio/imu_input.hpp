#pragma once
// The IMU stream as both odometries see it: readings scaled to SI units, samples that are not
// finite or not newer than the previous one dropped, gaps noticed, and each axis flagged when it
// reads at or near its range (Point-LIO's check_satu: such a reading is the clipping limit, not
// the motion, and must not enter an update).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <optional>

#include "core/imu_sample.hpp"
#include "lio/odometry.hpp"

namespace stepaside::lio {

inline constexpr double kStandardGravity = 9.80665;  ///< m/s^2

struct ImuInputConfig {
  double accel_scale = 1.0;
  double gyro_saturation = 35.0;
  double accel_saturation = 3.0 * kStandardGravity;
  double saturation_fraction = 0.99;
  double max_gap = 0.05;

  template <class V>
  void visit(V& v) {
    v("accel_scale", accel_scale,
      "m/s^2 per accelerometer unit: 1 for m/s^2, 9.80665 for a driver that reports g (Livox)");
    v("gyro_saturation", gyro_saturation, "gyro range, rad/s (Point-LIO satu_gyro 35)");
    v("accel_saturation", accel_saturation,
      "accelerometer range after scaling, m/s^2 (Point-LIO satu_acc 3.0 g)");
    v("saturation_fraction", saturation_fraction,
      "an axis reading at least this fraction of its range counts as saturated (Point-LIO: 0.99)");
    v("max_gap", max_gap, "a longer time between IMU samples is counted as a gap, s");
  }
};

/// An accepted IMU sample in SI units, with the axes that may be used in an update.
struct ImuReading {
  ImuSample sample;
  std::array<bool, 3> gyro_ok{true, true, true};
  std::array<bool, 3> accel_ok{true, true, true};
};

class ImuGate {
 public:
  explicit ImuGate(const ImuInputConfig& config = {}) : config_(config) {}

  /// The reading, or nothing if the sample is dropped (counted in `counters`).
  std::optional<ImuReading> accept(const ImuSample& raw, OdometryCounters& counters);
  /// Restarts the stream at time t (at (re-)initialisation): samples older than t are late.
  void reset(Time t) { last_stamp_ = std::nextafter(t, -INFINITY); }

 private:
  ImuInputConfig config_;
  std::optional<Time> last_stamp_;
};

}  // namespace stepaside::lio
