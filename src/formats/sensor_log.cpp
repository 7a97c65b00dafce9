#include "formats/sensor_log.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstring>
#include <sstream>

namespace stepaside::formats {

namespace {

constexpr char kMagic[8] = {'S', 'A', 'L', 'I', 'D', 'A', 'R', '1'};
constexpr std::size_t kPointBytes = 28;
// A frame of the MID360 has ~20k points; anything past this is a corrupt count, not data.
constexpr std::uint32_t kMaxPointsPerFrame = 10'000'000;

std::ofstream open_out(const std::filesystem::path& p, std::ios::openmode mode = std::ios::out) {
  std::ofstream f(p, mode);
  if (!f) throw FormatError(fmt::format("{}: cannot write file", p.string()));
  return f;
}

template <class T>
void put(std::string& buf, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));  // the formats are little-endian, as is every target we build for
  buf.append(bytes, sizeof(T));
}

template <class T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Reads a CSV with a header line and `columns` finite numbers per row.
template <class Row>
void read_csv(const std::filesystem::path& path, std::size_t columns, Row&& row) {
  std::ifstream in(path);
  if (!in) throw FormatError(fmt::format("{}: cannot open file", path.string()));
  std::string line;
  int line_no = 0;
  std::vector<double> values;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 || line.empty()) continue;  // header
    values.clear();
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v))
        throw FormatError(fmt::format("{}:{}: '{}' is not a finite number", path.string(), line_no, cell));
      values.push_back(v);
    }
    if (values.size() != columns)
      throw FormatError(fmt::format("{}:{}: expected {} columns, got {}", path.string(), line_no, columns, values.size()));
    row(values);
  }
}

}  // namespace

SensorLogWriter::SensorLogWriter(const std::filesystem::path& dir, const nlohmann::json& meta) {
  std::filesystem::create_directories(dir);
  open_out(dir / "meta.json") << meta.dump(2) << "\n";
  lidar_ = open_out(dir / "lidar.bin", std::ios::binary);
  lidar_.write(kMagic, sizeof(kMagic));
  imu_ = open_out(dir / "imu.csv");
  imu_ << "t,gx,gy,gz,ax,ay,az\n";
  poses_ = open_out(dir / "poses.csv");
  poses_ << "t,x,y,z,qw,qx,qy,qz\n";
  people_ = open_out(dir / "people.csv");
  people_ << "t,id,x,y,vx,vy\n";
}

void SensorLogWriter::write(const PointFrame& frame) {
  std::string buf;
  buf.reserve(12 + frame.points.size() * kPointBytes);
  put<double>(buf, frame.stamp);
  put<std::uint32_t>(buf, static_cast<std::uint32_t>(frame.points.size()));
  for (const LidarPoint& p : frame.points) {
    put<float>(buf, p.x);
    put<float>(buf, p.y);
    put<float>(buf, p.z);
    put<float>(buf, p.intensity);
    put<float>(buf, p.dt);
    put<std::int32_t>(buf, p.label);
    put<std::uint8_t>(buf, p.line);
    buf.append(3, '\0');
  }
  lidar_.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void SensorLogWriter::write(const ImuSample& s) {
  imu_ << fmt::format("{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.stamp, s.gyro.x(), s.gyro.y(),
                      s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z());
}

void SensorLogWriter::write(const StampedPose& p) {
  const auto& q = p.pose.q;
  poses_ << fmt::format("{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", p.t, p.pose.t.x(),
                        p.pose.t.y(), p.pose.t.z(), q.w(), q.x(), q.y(), q.z());
}

void SensorLogWriter::write(const PersonSample& p) {
  people_ << fmt::format("{:.6f},{},{:.6f},{:.6f},{:.6f},{:.6f}\n", p.t, p.id, p.position.x(), p.position.y(),
                         p.velocity.x(), p.velocity.y());
}

std::vector<PointFrame> parse_lidar_log(const std::string& data, const std::string& name) {
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    throw FormatError(fmt::format("{}: not a stepaside LiDAR log (bad magic)", name));
  std::vector<PointFrame> frames;
  std::size_t pos = sizeof(kMagic);
  while (pos < data.size()) {
    const std::size_t index = frames.size();
    if (data.size() - pos < 12) throw FormatError(fmt::format("{}: frame {}: truncated header", name, index));
    PointFrame frame;
    frame.stamp = get<double>(data.data() + pos);
    const auto n = get<std::uint32_t>(data.data() + pos + 8);
    pos += 12;
    if (!std::isfinite(frame.stamp)) throw FormatError(fmt::format("{}: frame {}: stamp is not finite", name, index));
    if (n > kMaxPointsPerFrame || (data.size() - pos) / kPointBytes < n)
      throw FormatError(fmt::format("{}: frame {}: {} points announced, {} bytes left", name, index, n, data.size() - pos));
    frame.points.resize(n);
    for (LidarPoint& p : frame.points) {
      const char* b = data.data() + pos;
      p.x = get<float>(b);
      p.y = get<float>(b + 4);
      p.z = get<float>(b + 8);
      p.intensity = get<float>(b + 12);
      p.dt = get<float>(b + 16);
      p.label = get<std::int32_t>(b + 20);
      p.line = get<std::uint8_t>(b + 24);
      pos += kPointBytes;
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

SensorLog read_sensor_log(const std::filesystem::path& dir) {
  SensorLog log;
  {
    const auto path = dir / "meta.json";
    std::ifstream in(path);
    if (!in) throw FormatError(fmt::format("{}: cannot open file", path.string()));
    try {
      log.meta = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw FormatError(fmt::format("{}: {}", path.string(), e.what()));
    }
  }
  {
    const auto path = dir / "lidar.bin";
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FormatError(fmt::format("{}: cannot open file", path.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    log.frames = parse_lidar_log(ss.str(), path.string());
  }
  read_csv(dir / "imu.csv", 7, [&](const std::vector<double>& v) {
    log.imu.push_back({v[0], {v[1], v[2], v[3]}, {v[4], v[5], v[6]}});
  });
  read_csv(dir / "poses.csv", 8, [&](const std::vector<double>& v) {
    log.poses.push_back({v[0], Pose3(Eigen::Quaterniond(v[4], v[5], v[6], v[7]), Eigen::Vector3d(v[1], v[2], v[3]))});
  });
  read_csv(dir / "people.csv", 6, [&](const std::vector<double>& v) {
    log.people.push_back({v[0], static_cast<std::int32_t>(v[1]), {v[2], v[3]}, {v[4], v[5]}});
  });
  return log;
}

}  // namespace stepaside::formats
