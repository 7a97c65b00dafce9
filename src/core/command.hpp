#pragma once

namespace stepaside {

/// Body-frame velocity command (REP-103: x forward, y left, yaw counter-clockwise).
struct Command {
  double vx = 0.0;  ///< m/s
  double vy = 0.0;  ///< m/s
  double wz = 0.0;  ///< rad/s
};

}  // namespace stepaside
