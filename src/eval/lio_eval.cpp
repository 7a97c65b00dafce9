#include "eval/lio_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/cpu_time.hpp"
#include "core/statistics.hpp"
#include "eval/json_number.hpp"
#include "eval/lio_report.hpp"
#include "eval/progress.hpp"
#include "eval/sim_run.hpp"
#include "formats/pcd.hpp"
#include "lio/make_odometry.hpp"
#include "perception/posed_cloud.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"

namespace stepaside::eval {
namespace {

constexpr double kRpeDistance = 10.0;  // m


struct Rpe {
  double trans = NAN, rot_deg = NAN;
};

// Mean relative pose error over every stretch of kRpeDistance of true path starting at a frame.
Rpe relative_pose_error(const std::vector<Pose3>& est, const std::vector<Pose3>& truth) {
  std::vector<double> along(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i) along[i] = along[i - 1] + (truth[i].t - truth[i - 1].t).norm();
  double sum_t = 0.0, sum_r = 0.0;
  int n = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i);
    while (j < truth.size() && along[j] - along[i] < kRpeDistance) ++j;
    if (j == truth.size()) break;
    const Pose3 d_est = est[i].inverse() * est[j];
    const Pose3 d_true = truth[i].inverse() * truth[j];
    const Pose3 e = d_true.inverse() * d_est;
    sum_t += e.t.norm();
    sum_r += so3_log(e.q).norm() * 180.0 / M_PI;
    ++n;
  }
  if (n == 0) return {};
  return {sum_t / n, sum_r / n};
}

// Points every `spacing` on the rectangle corner + a u + b v, 0 <= a, b <= 1 (|u|, |v| its sides).
void sample_rectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                      double spacing, std::vector<Eigen::Vector3d>& out) {
  const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / spacing)));
  const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / spacing)));
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) out.push_back(corner + (i / double(nu)) * u + (j / double(nv)) * v);
}

}  // namespace

lio::LioConfig config_for_scenario(const sim::Scenario& sc, lio::LioConfig c) {
  c.extrinsics.lidar_mount = sc.lidar.mount_xyz;
  c.extrinsics.lidar_mount_rpy = sc.lidar.mount_rpy;
  c.extrinsics.lidar_in_imu = -sc.imu.lidar_to_imu;  // the simulated IMU's axes are the LiDAR's
  c.extrinsics.lidar_in_imu_rpy.setZero();
  c.imu.accel_scale = sc.imu.accel_in_g ? lio::kStandardGravity : 1.0;
  c.imu.gyro_saturation = sc.imu.gyro_range;
  c.imu.accel_saturation = sc.imu.accel_range;
  return c;
}

std::vector<Eigen::Vector3d> known_map_points(const sim::Scenario& sc, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) throw std::invalid_argument("known_map_points: spacing must be > 0");
  const sim::WorldSpec& w = sc.world;
  const sim::StaticWorld world(w.map, w.wall_height, w.boxes, w.cylinders, w.ceiling_height);
  std::vector<Eigen::Vector3d> out;
  // Floor (and ceiling) over the rasterised footprint's extent: the map's, or the boxes' and
  // cylinders' with a margin on an open floor.
  const OccupancyGrid& extent = world.footprint();
  if (!extent.empty()) {
    const Eigen::Vector2d lo = extent.origin, size = extent.extent_max() - extent.origin;
    sample_rectangle({lo.x(), lo.y(), 0.0}, {size.x(), 0, 0}, {0, size.y(), 0}, spacing, out);
    if (w.ceiling_height > 0.0)
      sample_rectangle({lo.x(), lo.y(), w.ceiling_height}, {size.x(), 0, 0}, {0, size.y(), 0}, spacing, out);
  }
  // Walls: the faces of occupied cells that border a free cell, extruded to the wall height.
  const OccupancyGrid& m = w.map;
  const double r = m.resolution;
  const Eigen::Vector3d up(0.0, 0.0, w.wall_height);
  const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
  for (int row = 0; row < m.height; ++row)
    for (int col = 0; col < m.width; ++col) {
      if (!m.occupied(col, row)) continue;
      const Eigen::Vector2d c = m.center_of(col, row);
      for (int k = 0; k < 4; ++k) {
        if (!m.in_bounds(col + dc[k], row + dr[k]) || m.occupied(col + dc[k], row + dr[k])) continue;
        const Eigen::Vector2d n(dc[k], dr[k]), along(-dr[k], dc[k]);
        const Eigen::Vector2d start = c + 0.5 * r * n - 0.5 * r * along;
        sample_rectangle({start.x(), start.y(), 0.0}, {r * along.x(), r * along.y(), 0.0}, up, spacing, out);
      }
    }
  for (const sim::Box& b : w.boxes) {
    const Eigen::Vector3d ex(std::cos(b.yaw), std::sin(b.yaw), 0.0), ey(-ex.y(), ex.x(), 0.0);
    const Eigen::Vector3d hx = 0.5 * b.size.x() * ex, hy = 0.5 * b.size.y() * ey;
    const Eigen::Vector3d bottom = b.center - Eigen::Vector3d(0, 0, 0.5 * b.size.z());
    const Eigen::Vector3d height(0.0, 0.0, b.size.z());
    const Eigen::Vector3d corners[4] = {bottom - hx - hy, bottom + hx - hy, bottom + hx + hy, bottom - hx + hy};
    for (int k = 0; k < 4; ++k) sample_rectangle(corners[k], corners[(k + 1) % 4] - corners[k], height, spacing, out);
    sample_rectangle(corners[0] + height, 2.0 * hx, 2.0 * hy, spacing, out);
  }
  for (const sim::Cylinder& c : w.cylinders) {
    const int around = std::max(8, static_cast<int>(std::ceil(2.0 * M_PI * c.radius / spacing)));
    const int up_n = std::max(1, static_cast<int>(std::ceil(c.height / spacing)));
    for (int i = 0; i < around; ++i) {
      const double a = 2.0 * M_PI * i / around;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const Eigen::Vector2d rim = c.center + c.radius * dir;
      for (int j = 0; j <= up_n; ++j) out.emplace_back(rim.x(), rim.y(), c.height * j / up_n);
      for (double s = 0.0; s < c.radius; s += spacing) {
        const Eigen::Vector2d p = c.center + s * dir;
        out.emplace_back(p.x(), p.y(), c.height);
      }
    }
  }
  return out;
}

LioEvalResult run_lio_eval(const sim::Scenario& sc, const LioEvalOptions& options) {
  const lio::LioConfig config = config_for_scenario(sc, options.config);
  const auto odometry = lio::make_odometry(config);
  auto controller = make_controller(sc.controller, sc);
  sim::Simulator sim(sc);
  const Pose3 T_base_lidar = sim.T_base_lidar();
  std::vector<StampedPose> truth{{0.0, sim.truth().T_world_base}};
  odometry->initialize(truth.front().pose, 0.0);
  std::size_t prior_map_points = 0;
  if (!options.prior_map.empty()) {
    std::vector<Eigen::Vector3d> prior;
    if (options.prior_map == "known") {
      prior = known_map_points(sc);
    } else {
      const formats::PcdCloud cloud = formats::read_pcd(options.prior_map);
      prior.reserve(cloud.frame.points.size());
      // A PCD may hold NaN returns (formats/pcd.hpp keeps them as stored): not map points.
      for (const LidarPoint& p : cloud.frame.points)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) prior.emplace_back(p.x, p.y, p.z);
    }
    if (prior.empty()) throw std::invalid_argument("prior map " + options.prior_map + " has no points");
    odometry->seed_map(prior);
    prior_map_points = prior.size();
  }
  // What the odometry's map holds before the first frame: the seeded prior, downsampled.
  const std::size_t map_points_at_start = odometry->map_points().size();

  LioEvalResult result;
  std::vector<Pose3> est_ends, true_ends;
  std::vector<double> frame_ms;
  double sum_sq = 0.0, max_error = 0.0, deskew_sum = 0.0;
  std::size_t deskew_n = 0;
  // The high-rate odometry: every pose the filter put out (OdometryFrame::trajectory) and the
  // time they span.
  std::size_t trajectory_samples = 0;
  Time first_sample = NAN, last_sample = NAN;
  int divergences = 0;
  lio::OdometryCounters counters;
  ProgressBar bar(fmt::format("eval lio {} {}", odometry->name(), sc.name), options.progress);
  Command cmd;
  while (!sim.done()) {
    const sim::SensorData& data = sim.advance(cmd);
    cmd = controller->step(data);
    // Only the last second of truth is needed to interpolate at this period's times.
    if (truth.size() > 400) truth.erase(truth.begin(), truth.end() - 200);
    truth.insert(truth.end(), data.truth_poses.begin(), data.truth_poses.end());
    const double cpu0 = 1e3 * thread_cpu_seconds();
    for (const auto& s : data.imu) odometry->push_imu(s);
    std::vector<lio::OdometryFrame> outs;
    for (const auto& f : data.lidar_frames) outs.push_back(odometry->push_frame(f));
    const double ms = 1e3 * thread_cpu_seconds() - cpu0;
    if (!outs.empty()) frame_ms.push_back(ms / static_cast<double>(outs.size()));

    for (std::size_t k = 0; k < outs.size(); ++k) {
      const lio::OdometryFrame& out = outs[k];
      const PointFrame& frame = data.lidar_frames[k];
      counters = out.counters;
      if (out.health == lio::OdometryHealth::kDiverged) ++divergences;
      if (out.health == lio::OdometryHealth::kInitializing) continue;
      if (!out.trajectory.empty()) {
        trajectory_samples += out.trajectory.size();
        if (std::isnan(first_sample)) first_sample = out.trajectory.front().t;
        last_sample = out.trajectory.back().t;
      }
      const Pose3 T_true = perception::pose_at(truth, out.stamp);
      const double e = (out.T_map_base.t - T_true.t).norm();
      sum_sq += e * e;
      max_error = std::max(max_error, e);
      est_ends.push_back(out.T_map_base);
      true_ends.push_back(T_true);

      // Deskew: each output point against where the measured point truly was, both relative to
      // their frame-end base pose.
      const Pose3 est_end_inv = out.T_map_base.inverse(), true_end_inv = T_true.inverse();
      double frame_sum = 0.0;
      for (std::size_t i = 0; i < out.points.size(); ++i) {
        const LidarPoint& p = frame.points[out.source_index[i]];
        const Time t = frame.stamp + static_cast<double>(p.dt);
        const Eigen::Vector3d world = perception::pose_at(truth, t) * T_base_lidar * Eigen::Vector3d(p.x, p.y, p.z);
        frame_sum += (est_end_inv * out.points[i].cast<double>() - true_end_inv * world).norm();
      }
      deskew_sum += frame_sum;
      deskew_n += out.points.size();
      result.frames.push_back({out.stamp, e, std::abs(wrap_angle(out.T_map_base.yaw() - T_true.yaw())) * 180.0 / M_PI,
                               out.points.empty() ? 0.0 : frame_sum / static_cast<double>(out.points.size())});
    }
    bar.update(sim.time() / sc.duration, fmt::format("t={:.1f} s", sim.time()));
  }
  bar.finish();

  const Rpe rpe = relative_pose_error(est_ends, true_ends);
  const double n = static_cast<double>(est_ends.size());
  const double sample_span = last_sample - first_sample;
  const double output_rate = sample_span > 0.0 ? static_cast<double>(trajectory_samples) / sample_span : NAN;
  result.summary = {
      {"scenario", sc.name},
      {"odometry", odometry->name()},
      {"duration_s", sc.duration},
      {"prior_map", options.prior_map.empty() ? nlohmann::json() : nlohmann::json(options.prior_map)},
      {"prior_map_points", prior_map_points},
      {"map_points_at_start", map_points_at_start},
      {"frames", est_ends.size()},
      {"divergences", divergences},
      {"ate_rmse_m", number_or_null(n > 0 ? std::sqrt(sum_sq / n) : NAN)},
      {"rpe_trans_m_per_10m", number_or_null(rpe.trans)},
      {"rpe_rot_deg_per_10m", number_or_null(rpe.rot_deg)},
      {"max_error_m", max_error},
      {"deskew_error_m", number_or_null(deskew_n > 0 ? deskew_sum / static_cast<double>(deskew_n) : NAN)},
      {"ms_per_frame_median", percentile(frame_ms, 0.5)},
      {"ms_per_frame_p99", percentile(frame_ms, 0.99)},
      {"output_rate_hz", number_or_null(output_rate)},
      {"trajectory_samples", trajectory_samples},
      {"counters",
       {{"imu_nonfinite", counters.imu_nonfinite},
        {"imu_out_of_order", counters.imu_out_of_order},
        {"imu_gaps", counters.imu_gaps},
        {"imu_saturated_axes", counters.imu_saturated_axes},
        {"points_nonfinite", counters.points_nonfinite},
        {"points_blind", counters.points_blind},
        {"points_late", counters.points_late},
        {"rejected_updates", counters.rejected_updates}}}};
  std::filesystem::create_directories(options.out_dir);
  result.summary_path = options.out_dir / "lio.json";
  std::ofstream(result.summary_path) << result.summary.dump(2) << "\n";
  result.report_path = options.out_dir / "report.html";
  write_lio_report(result.report_path, result.summary, result.frames);
  return result;
}

}  // namespace stepaside::eval
