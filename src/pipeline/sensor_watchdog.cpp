#include "pipeline/sensor_watchdog.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace stepaside::pipeline {

SensorWatchdog::SensorWatchdog(std::vector<std::string> names, double timeout) : timeout_(timeout) {
  for (std::string& n : names) streams_.push_back({std::move(n), std::nullopt});
}

bool SensorWatchdog::watches(const std::string& name) const {
  return std::any_of(streams_.begin(), streams_.end(), [&](const Stream& s) { return s.name == name; });
}

void SensorWatchdog::feed(const std::string& name, Time t) {
  for (Stream& s : streams_)
    if (s.name == name) {
      s.last = s.last ? std::max(*s.last, t) : t;
      return;
    }
  throw std::invalid_argument("SensorWatchdog: unknown stream " + name);
}

std::optional<std::string> SensorWatchdog::stale(Time now) const {
  for (const Stream& s : streams_) {
    if (!s.last) return fmt::format("no {} data yet: stopped", s.name);
    if (now - *s.last > timeout_)
      return fmt::format("{} stale ({:.2f} s since the last data, limit {:.2f} s): stopped", s.name, now - *s.last,
                         timeout_);
  }
  return std::nullopt;
}

}  // namespace stepaside::pipeline
