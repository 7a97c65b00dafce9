#pragma once
// The recording format of `stepaside sim --record DIR` (documented in docs/recording.md):
//
//   DIR/meta.json    scenario name, seed, extrinsics (T_base_lidar, T_base_imu), sensor settings
//   DIR/lidar.bin    LiDAR frames, binary little-endian (layout below)
//   DIR/imu.csv      t,gx,gy,gz,ax,ay,az                (IMU frame; rad/s and m/s^2 or g, see meta)
//   DIR/poses.csv    t,x,y,z,qw,qx,qy,qz                (true base pose in the world, at IMU rate)
//   DIR/people.csv   t,id,x,y,vx,vy                     (true people, present ones, each control period)
//
// lidar.bin: the 8 bytes "SALIDAR1", then per frame: float64 stamp, uint32 point count, and per
// point 28 bytes: float32 x, y, z, intensity, dt; int32 label; uint8 line; 3 zero bytes.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/imu_sample.hpp"
#include "core/point_frame.hpp"
#include "core/pose.hpp"
#include "formats/format_error.hpp"

namespace stepaside::formats {

struct PersonSample {
  Time t = 0.0;
  std::int32_t id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

class SensorLogWriter {
 public:
  /// Creates DIR (and parents) and the files in it; `meta` goes to meta.json.
  SensorLogWriter(const std::filesystem::path& dir, const nlohmann::json& meta);
  void write(const PointFrame& frame);
  void write(const ImuSample& sample);
  void write(const StampedPose& pose);
  void write(const PersonSample& person);

 private:
  std::ofstream lidar_, imu_, poses_, people_;
};

struct SensorLog {
  nlohmann::json meta;
  std::vector<PointFrame> frames;
  std::vector<ImuSample> imu;
  std::vector<StampedPose> poses;
  std::vector<PersonSample> people;
};

/// Reads a recording back; a malformed file throws FormatError naming the file and the line
/// (or the frame, for lidar.bin).
SensorLog read_sensor_log(const std::filesystem::path& dir);
/// The frames of a lidar.bin held in memory; `name` is used in error messages.
std::vector<PointFrame> parse_lidar_log(const std::string& bytes, const std::string& name);

}  // namespace stepaside::formats
