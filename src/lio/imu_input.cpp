#include "lio/imu_input.hpp"

#include <cmath>

namespace stepaside::lio {

std::optional<ImuReading> ImuGate::accept(const ImuSample& raw, OdometryCounters& counters) {
  if (!std::isfinite(raw.stamp) || !raw.gyro.allFinite() || !raw.accel.allFinite()) {
    ++counters.imu_nonfinite;
    return std::nullopt;
  }
  if (last_stamp_ && raw.stamp <= *last_stamp_) {
    ++counters.imu_out_of_order;
    return std::nullopt;
  }
  if (last_stamp_ && raw.stamp - *last_stamp_ > config_.max_gap) ++counters.imu_gaps;
  last_stamp_ = raw.stamp;

  ImuReading r;
  r.sample = raw;
  r.sample.accel = raw.accel * config_.accel_scale;
  const double gyro_limit = config_.saturation_fraction * config_.gyro_saturation;
  const double accel_limit = config_.saturation_fraction * config_.accel_saturation;
  for (int i = 0; i < 3; ++i) {
    r.gyro_ok[i] = std::abs(r.sample.gyro[i]) < gyro_limit;
    r.accel_ok[i] = std::abs(r.sample.accel[i]) < accel_limit;
    counters.imu_saturated_axes += !r.gyro_ok[i];
    counters.imu_saturated_axes += !r.accel_ok[i];
  }
  return r;
}

}  // namespace stepaside::lio
