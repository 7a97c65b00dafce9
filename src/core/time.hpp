#pragma once
// Time in stepaside is a double in seconds (REP-103). Sensor stamps are seconds since an epoch
// chosen by the front end (the simulator starts at 0; the ROS 2 node subtracts its first stamp),
// which keeps sub-microsecond resolution over days.

namespace stepaside {

using Time = double;  ///< seconds since the front end's epoch

}  // namespace stepaside
