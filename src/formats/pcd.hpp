#pragma once
// PCL's PCD point cloud files (v0.5-0.7): a text header (FIELDS, SIZE, TYPE, COUNT, WIDTH,
// HEIGHT, VIEWPOINT, POINTS, DATA) followed by the data, `ascii` (one point per line),
// `binary` (little-endian, point after point) or `binary_compressed` (two uint32, compressed
// and uncompressed size, then LZF of the data laid out field after field).
//
// What a robot needs is read into a PointFrame: x y z (required), intensity, a per-point time
// (`timestamp` or `time`, seconds, absolute or relative) and the laser line (`ring` or `line`).
// Other fields are skipped. Fields may come in any order with any SIZE/TYPE the header declares.
// Invalid returns are kept as stored (NaN or zero points), since deciding what is invalid is the
// consumer's job.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/point_frame.hpp"
#include "core/pose.hpp"

namespace stepaside::formats {

struct PcdField {
  std::string name;
  char type = 'F';  ///< 'I' signed integer, 'U' unsigned integer, 'F' floating point
  int size = 4;     ///< bytes per element: 1, 2, 4, 8 (F: 4 or 8)
  int count = 1;    ///< elements per point
};

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t width = 0, height = 0;  ///< height > 1: an organized cloud, row-major
  Pose3 viewpoint;                    ///< acquisition pose (VIEWPOINT tx ty tz qw qx qy qz)
  PcdData data = PcdData::kAscii;
};

struct PcdCloud {
  PcdHeader header;
  /// The points in file order. With a time field, `stamp` is the earliest point time and each
  /// point's `dt` is its time minus `stamp`; without, stamp = 0 and dt = 0. Points are not
  /// sorted by time. Labels are kLabelUnknown.
  PointFrame frame;
  bool has_intensity = false;
  bool has_time = false;
  bool has_line = false;
};

/// Parses a PCD file held in memory; `name` is used in error messages. Throws FormatError
/// ("name:line: KEY: problem" for the header, "name: DATA ...: problem" for the data) on any
/// inconsistency; allocations are bounded by the size of `bytes`.
PcdCloud parse_pcd(std::string_view bytes, const std::string& name);
PcdCloud read_pcd(const std::filesystem::path& path);

}  // namespace stepaside::formats
