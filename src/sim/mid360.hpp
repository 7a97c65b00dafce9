#pragma once
// Livox MID360 model: 360 deg x (-7..+52 deg) field of view, 200,000 points/s in 4 laser lines,
// a non-repetitive pattern whose coverage of the field of view grows with integration time, and
// per-point timestamps: every point is cast from the sensor pose at its own instant, so motion
// distortion is physically there. The pattern model is documented in docs/simulator.md.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/pose.hpp"
#include "core/random.hpp"
#include "core/point_frame.hpp"
#include "sim/person_body.hpp"
#include "sim/world.hpp"

namespace stepaside::sim {

struct Mid360Config {
  double frame_rate = 10.0;             ///< frames per second
  double points_per_second = 200000.0;  ///< all 4 lines together
  double elevation_min_deg = -7.0;
  double elevation_max_deg = 52.0;
  double range_min = 0.1;               ///< m; closer returns are dropped (blind zone)
  double range_max = 40.0;              ///< m; farther surfaces give no return
  double range_noise_sigma = 0.02;      ///< m, Gaussian on the range
  double angular_noise_sigma_deg = 0.15;  ///< isotropic Gaussian pointing error, per axis
  double dropout_probability = 0.0;     ///< chance that a return is lost, independent per point
  /// Sensor pose on the robot base (x forward, y left, z up; roll, pitch, yaw in rad).
  Eigen::Vector3d mount_xyz = Eigen::Vector3d(0.2, 0.0, 0.15);
  Eigen::Vector3d mount_rpy = Eigen::Vector3d::Zero();

  template <class V>
  void visit(V& v) {
    v("rate", frame_rate, "frames per second (the driver's publish_freq)");
    v("points_per_second", points_per_second, "points per second over all 4 lines");
    v("elevation_min_deg", elevation_min_deg, "lower edge of the vertical field of view, deg");
    v("elevation_max_deg", elevation_max_deg, "upper edge of the vertical field of view, deg");
    v("range_min", range_min, "blind zone: closer returns are dropped, m");
    v("range_max", range_max, "farther surfaces return nothing, m");
    v("range_noise", range_noise_sigma, "range noise standard deviation, m");
    v("angular_noise_deg", angular_noise_sigma_deg, "beam direction noise standard deviation, deg");
    v("dropout", dropout_probability, "probability that a return is lost");
    v("mount", mount_xyz, "sensor position on the base [x, y, z], m");
    v("mount_rpy", mount_rpy, "sensor orientation on the base [roll, pitch, yaw], rad");
  }
};

/// The scene a frame is cast into: the static world and the people at the two ends of a short
/// interval; people are interpolated to each point's time.
struct LidarScene {
  const StaticWorld* world = nullptr;
  Time t0 = 0.0, t1 = 0.0;
  const std::vector<PersonBody>* people_t0 = nullptr;  ///< same people, same order, at t0 and t1
  const std::vector<PersonBody>* people_t1 = nullptr;
};

class Mid360 {
 public:
  explicit Mid360(const Mid360Config& config, std::uint64_t seed = 1);

  const Mid360Config& config() const { return config_; }
  Pose3 T_base_lidar() const;

  /// Beam direction (unit, LiDAR frame, noise-free) and line of the global point index k,
  /// emitted at time k / points_per_second.
  Eigen::Vector3d beam_direction(std::uint64_t k, std::uint8_t* line = nullptr) const;

  /// Appends to `frame` every point whose emission time lies in [scene.t0, scene.t1) (points
  /// get dt relative to frame.stamp, which the caller sets), casting each from the sensor pose
  /// interpolated between T_world_lidar_t0 and T_world_lidar_t1 at its own time. Successive
  /// calls continue the pattern: no point is emitted twice, and points of skipped time are lost.
  void scan(const LidarScene& scene, const Pose3& T_world_lidar_t0,
            const Pose3& T_world_lidar_t1, PointFrame& frame);

 private:
  Mid360Config config_;
  Rng rng_;
  std::uint64_t next_index_ = 0;  ///< global index of the next point to emit
};

}  // namespace stepaside::sim
