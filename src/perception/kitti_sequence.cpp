#include "perception/kitti_sequence.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stepaside::perception {

std::vector<PosedScan> read_kitti_sequence(const std::filesystem::path& dir, const std::filesystem::path& poses) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".bin") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir.string() + ": no .bin scans");

  std::ifstream pose_in(poses);
  if (!pose_in) throw std::runtime_error(poses.string() + ": cannot open");
  std::vector<Pose3> pose_list;
  std::string line;
  for (int n = 1; std::getline(pose_in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    double m[12];
    for (double& v : m)
      if (!(fields >> v) || !std::isfinite(v))
        throw std::runtime_error(poses.string() + ":" + std::to_string(n) + ": expected 12 finite numbers (a 3x4 pose)");
    std::string rest;
    if (fields >> rest) throw std::runtime_error(poses.string() + ":" + std::to_string(n) + ": more than 12 numbers");
    Eigen::Matrix3d R;
    R << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
    if (!(std::abs(R.determinant() - 1.0) < 1e-3 && (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-3))
      throw std::runtime_error(poses.string() + ":" + std::to_string(n) + ": the 3x3 part is not a rotation");
    pose_list.emplace_back(R, Eigen::Vector3d(m[3], m[7], m[11]));
  }
  if (pose_list.size() != files.size())
    throw std::runtime_error(poses.string() + ": " + std::to_string(pose_list.size()) + " poses for " +
                             std::to_string(files.size()) + " scans in " + dir.string());

  std::vector<PosedScan> scans;
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::ifstream in(files[k], std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw std::runtime_error(files[k].string() + ": cannot read");
    if (bytes.size() % 16 != 0)
      throw std::runtime_error(
          files[k].string() + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of 16-byte points");
    PosedScan scan;
    scan.T_world_sensor = pose_list[k];
    scan.points.resize(bytes.size() / 16);
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      float xyz[3];
      std::memcpy(xyz, bytes.data() + 16 * i, sizeof xyz);
      scan.points[i] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace stepaside::perception
