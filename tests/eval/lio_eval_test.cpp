// `stepaside eval lio` end to end (issue 3): a short stretch of the corridor walk with each
// odometry in the loop, lio.json's keys, the point-wise ATE bound and the high-rate output.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/temp_dir.hpp"
#include "eval/lio_eval.hpp"
#include "sim/scenario.hpp"
#include "core/occupancy_grid.hpp"

namespace stepaside::eval {
namespace {

class LioEval : public testing::TempDirTest {
 protected:
  static sim::Scenario corridor() {
    return sim::load_scenario(std::string(STEPASIDE_SOURCE_DIR) + "/scenarios/corridor_single.yaml");
  }
  LioEvalResult run(const std::string& odometry, double duration, const std::string& prior_map = "") {
    sim::Scenario scenario = corridor();
    scenario.duration = duration;
    LioEvalOptions options;
    options.config.odometry = odometry;
    options.prior_map = prior_map;
    options.out_dir = dir_;
    options.progress = false;
    return run_lio_eval(scenario, options);
  }
};

TEST_F(LioEval, PointwiseMeetsTheAteBoundAndWritesEveryKey) {
  const LioEvalResult r = run("pointwise", 3.0);
  const nlohmann::json& s = r.summary;
  SCOPED_TRACE(s.dump());
  for (const char* key : {"ate_rmse_m", "rpe_trans_m_per_10m", "rpe_rot_deg_per_10m", "max_error_m", "deskew_error_m",
                          "ms_per_frame_median", "ms_per_frame_p99", "output_rate_hz", "trajectory_samples",
                          "frames", "divergences", "counters", "prior_map", "prior_map_points",
                          "map_points_at_start"})
    EXPECT_TRUE(s.contains(key)) << key;
  // 3 s at 10 Hz; the first frame may still be settling the filter.
  EXPECT_GE(s.at("frames").get<int>(), 25);
  EXPECT_EQ(s.at("divergences").get<int>(), 0);
  EXPECT_LE(s.at("ate_rmse_m").get<double>(), 0.05);
  EXPECT_LE(s.at("max_error_m").get<double>(), 0.15);
  // Shorter than 10 m of path: no relative error, written as null rather than a made-up 0.
  EXPECT_TRUE(s.at("rpe_trans_m_per_10m").is_null());
  // A pose per 1 ms point group and per IMU sample: the issue asks for >= 1 kHz.
  EXPECT_GE(s.at("output_rate_hz").get<double>(), 1000.0);

  // The file on disk is what the summary says, and the report exists.
  std::ifstream in(r.summary_path);
  ASSERT_TRUE(in.good()) << r.summary_path;
  EXPECT_EQ(nlohmann::json::parse(in), s);
  EXPECT_TRUE(std::filesystem::exists(r.report_path));
}

TEST_F(LioEval, FrameOdometryDeskewsWorseThanPointwise) {
  const double pointwise = run("pointwise", 2.0).summary.at("deskew_error_m").get<double>();
  const nlohmann::json frame = run("frame", 2.0).summary;
  SCOPED_TRACE(frame.dump());
  // FrameLio registers the scan with one pose per IMU sample but no per-point update: its rate
  // is the IMU's (200 Hz in the scenario) and its in-frame compensation is coarser.
  EXPECT_GT(frame.at("output_rate_hz").get<double>(), 0.0);
  EXPECT_GT(frame.at("deskew_error_m").get<double>(), pointwise);
}

TEST_F(LioEval, KnownMapPointsLieOnTheWorldsSurfaces) {
  const sim::Scenario scenario = corridor();
  const auto points = known_map_points(scenario, 0.1);
  ASSERT_GT(points.size(), 1000u);
  const sim::StaticWorld world(scenario.world.map, scenario.world.wall_height, scenario.world.boxes,
                               scenario.world.cylinders, scenario.world.ceiling_height);
  // Every point is on the floor, the ceiling, or the face of an occupied map cell: a step of
  // just over half a cell along x or y from it lands in one.
  const OccupancyGrid& map = scenario.world.map;
  const double step = 0.51 * map.resolution;
  for (const Eigen::Vector3d& p : points) {
    ASSERT_TRUE(p.allFinite());
    if (std::abs(p.z()) < 1e-9 || std::abs(p.z() - scenario.world.ceiling_height) < 1e-9) continue;
    bool on_face = false;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(step, 0), Eigen::Vector2d(-step, 0), Eigen::Vector2d(0, step),
                                    Eigen::Vector2d(0, -step)}) {
      const auto cell = map.cell_of(p.head<2>() + d);
      on_face = on_face || (cell && map.occupied(cell->x(), cell->y()));
    }
    EXPECT_TRUE(on_face) << p.transpose();
    EXPECT_LE(p.z(), scenario.world.wall_height + 1e-9);
  }
  EXPECT_THROW(known_map_points(scenario, 0.0), std::invalid_argument);
}

TEST_F(LioEval, PriorMapIsSeededAndKeepsTheBound) {
  const nlohmann::json without = run("pointwise", 2.0).summary;
  const nlohmann::json s = run("pointwise", 2.0, "known").summary;
  SCOPED_TRACE(s.dump());
  EXPECT_EQ(s.at("prior_map").get<std::string>(), "known");
  EXPECT_GT(s.at("prior_map_points").get<int>(), 1000);
  // The odometry really starts with the map: without a prior it starts empty.
  EXPECT_EQ(without.at("map_points_at_start").get<int>(), 0);
  EXPECT_GT(s.at("map_points_at_start").get<int>(), 1000);
  EXPECT_EQ(s.at("divergences").get<int>(), 0);
  EXPECT_LE(s.at("ate_rmse_m").get<double>(), 0.05);
  // A map of the true world is no worse than one built on the way (1 cm slack for noise).
  EXPECT_LE(s.at("ate_rmse_m").get<double>(), without.at("ate_rmse_m").get<double>() + 0.01);
  EXPECT_THROW(run("pointwise", 1.0, (dir_ / "missing.pcd").string()), std::exception);
}

}  // namespace
}  // namespace stepaside::eval
