// What `stepaside node` prints on exit and writes with --stats: both kinds of stop side by side.
#include <gtest/gtest.h>

#include <string>

#include "ros2/node_stats.hpp"

namespace stepaside::ros2 {
namespace {

TEST(NodeStats, StopKindsDropTheFigures) {
  EXPECT_EQ(stop_kind("lidar stale (0.40 s since the last data, limit 0.30 s)"), "lidar stale");
  EXPECT_EQ(stop_kind("odometry initialising: no LiDAR frame yet"), "odometry initialising");
  EXPECT_EQ(stop_kind("sensors silent (no message for 0.59 s of wall time, limit 0.50 s; lidar 0.59 s): stopped"),
            "sensors silent");
  EXPECT_EQ(stop_kind(""), "");
}

TEST(NodeStats, TheExitLinesNameThePipelinesStopsNextToTheWatchdogs) {
  NodeStats s;
  s.cycles = 40;
  s.stopped_cycles = 12;
  s.stop_reasons = {{"lidar stale", 9}, {"no odometry data yet", 3}};
  s.silence_stops = 6;
  s.overhead_ms = {0.3, 0.1, 0.2};
  const std::string text = describe(s);
  EXPECT_NE(text.find("stopped 12 cycles on the Pipeline's safety stop (lidar stale 9, no odometry data yet 3), "
                      "held 6 control periods on the wall-clock watchdog (sensors silent)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("median 0.200 ms"), std::string::npos) << text;
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j["stopped_cycles"], 12u);
  EXPECT_EQ(j["stop_reasons"]["lidar stale"], 9u);
  EXPECT_EQ(j["silence_stops"], 6u);
  EXPECT_DOUBLE_EQ(j["overhead_ms_median"].get<double>(), 0.2);
}

TEST(NodeStats, NoCyclesIsNoTimeRatherThanACrash) {
  const NodeStats s;
  EXPECT_EQ(overhead_percentile(s, 0.5), 0.0);
  EXPECT_NE(describe(s).find("stopped 0 cycles on the Pipeline's safety stop, held 0"), std::string::npos) << describe(s);
  EXPECT_NE(describe(s).find("Pipeline excluded): no cycle ran"), std::string::npos) << describe(s);
}

}  // namespace
}  // namespace stepaside::ros2
