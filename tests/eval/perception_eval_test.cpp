// `stepaside eval perception` end to end (issue 4): the corridor walker seen with the improved
// odometry's poses, perception.json's keys and the first-detection bound; a bad pose source.

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "common/temp_dir.hpp"
#include "eval/perception_eval.hpp"
#include "sim/scenario.hpp"

namespace stepaside::eval {
namespace {

class PerceptionEval : public testing::TempDirTest {
 protected:
  static sim::Scenario corridor(double duration) {
    sim::Scenario sc = sim::load_scenario(std::string(STEPASIDE_SOURCE_DIR) + "/scenarios/corridor_single.yaml");
    sc.duration = duration;
    return sc;
  }
};

// The person walks toward the walking robot and comes into view (25 points) about 9 m away at
// 7.0 s; the first 9 s of the paper's corridor experiment. Measured: confirmed 0.2 s after
// coming into view (0.9 s with the former 3 hits and 0.2 m separation), precision 1.000.
TEST_F(PerceptionEval, CorridorWalkerIsConfirmedWithinHalfASecondWithPointwisePoses) {
  const PerceptionEvalResult r = run_perception_eval(corridor(9.0), "pointwise", dir_);
  const nlohmann::json& s = r.summary;
  SCOPED_TRACE(s.dump());
  for (const char* key : {"precision", "recall", "iou", "detection_rate", "false_tracks_per_min", "id_switches",
                          "velocity_rmse_mps", "first_detection_latency_s", "ms_per_frame_median", "ms_per_frame_p99"})
    EXPECT_TRUE(s.contains(key)) << key;
  ASSERT_TRUE(s["first_detection_latency_s"].is_number());
  EXPECT_LE(s["first_detection_latency_s"].get<double>(), 0.5);
  EXPECT_GE(s["precision"].get<double>(), 0.95);
  EXPECT_EQ(s["false_tracks_per_min"].get<double>(), 0.0);
  EXPECT_EQ(s["id_switches"].get<int>(), 0);
  EXPECT_EQ(r.details["frames_without_pose"].get<long>(), 0);
  EXPECT_TRUE(std::filesystem::exists(r.summary_path));
  EXPECT_TRUE(std::filesystem::exists(r.report_path));
}

TEST_F(PerceptionEval, UnknownPoseSourceIsRefusedBeforeAnythingRuns) {
  EXPECT_THROW(run_perception_eval(corridor(1.0), "gps", dir_), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "perception.json"));
}

}  // namespace
}  // namespace stepaside::eval
