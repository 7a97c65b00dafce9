#include "lio/odometry.hpp"

namespace stepaside::lio {

const char* to_string(OdometryHealth h) {
  switch (h) {
    case OdometryHealth::kInitializing: return "initializing";
    case OdometryHealth::kTracking: return "tracking";
    case OdometryHealth::kDiverged: return "diverged";
  }
  return "unknown";
}

}  // namespace stepaside::lio
