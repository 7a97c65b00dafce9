#pragma once
// A stale sensor makes the robot stop safely: the pipeline asks the watchdog each cycle whether
// every stream it depends on has delivered recently, and commands zero velocity (saying which
// stream and for how long) when one has not. A stream that never delivered is stale from the
// start, so a robot with an unplugged LiDAR never moves.

#include <optional>
#include <string>
#include <vector>

#include "core/time.hpp"

namespace stepaside::pipeline {

class SensorWatchdog {
 public:
  /// `names`: the streams to watch; `timeout`: s of silence after which a stream is stale.
  SensorWatchdog(std::vector<std::string> names, double timeout);

  bool watches(const std::string& name) const;
  /// The stream delivered data stamped t. Unknown names are a programming error (throw).
  void feed(const std::string& name, Time t);
  /// Why the robot must stop at `now` (the first stale stream), or nullopt when all are fresh.
  std::optional<std::string> stale(Time now) const;

 private:
  struct Stream {
    std::string name;
    std::optional<Time> last;
  };
  std::vector<Stream> streams_;
  double timeout_;
};

}  // namespace stepaside::pipeline
