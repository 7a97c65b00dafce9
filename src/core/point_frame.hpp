#pragma once
// One LiDAR frame: points in the sensor frame, each with its own time offset from the frame stamp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/time.hpp"

namespace stepaside {

/// Ground-truth label of a point, when the source knows it (the simulator does, a robot does not).
/// Values >= 1 are person ids (Person::id, 1-based), so `label > 0` means "on a person".
enum PointLabel : std::int32_t {
  kLabelUnknown = -1,  ///< no ground truth available
  kLabelStatic = 0,    ///< static world: walls, floor, boxes, ...
};

struct LidarPoint {
  float x = 0.f, y = 0.f, z = 0.f;  ///< metres, in the LiDAR frame at the instant `stamp + dt`
  float intensity = 0.f;            ///< reflectivity, 0-255 as the Livox driver reports it
  float dt = 0.f;                   ///< seconds since the frame stamp (>= 0)
  std::int32_t label = kLabelUnknown;
  std::uint8_t line = 0;            ///< laser line (the MID360 has 4)
};

struct PointFrame {
  Time stamp = 0.0;  ///< time of the first point of the frame
  std::vector<LidarPoint> points;
};

/// How far the frame reaches past its stamp: the largest finite point offset, s (0 when empty).
inline float last_point_dt(const PointFrame& frame) {
  float last = 0.f;
  for (const LidarPoint& p : frame.points)
    if (std::isfinite(p.dt)) last = std::max(last, p.dt);
  return last;
}

}  // namespace stepaside
