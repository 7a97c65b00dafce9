#include "formats/ros2_point_cloud.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "formats/format_error.hpp"

namespace stepaside::formats::ros2 {

namespace {

template <class T>
void store(char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}
template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

std::uint32_t datatype_size(std::uint8_t t) {
  switch (t) {
    case PointField::kInt8:
    case PointField::kUint8: return 1;
    case PointField::kInt16:
    case PointField::kUint16: return 2;
    case PointField::kInt32:
    case PointField::kUint32:
    case PointField::kFloat32: return 4;
    case PointField::kFloat64: return 8;
    default: return 0;
  }
}

// A field's value at p as a double, whatever its datatype.
double load_as_double(const char* p, std::uint8_t t) {
  switch (t) {
    case PointField::kInt8: return load<std::int8_t>(p);
    case PointField::kUint8: return load<std::uint8_t>(p);
    case PointField::kInt16: return load<std::int16_t>(p);
    case PointField::kUint16: return load<std::uint16_t>(p);
    case PointField::kInt32: return load<std::int32_t>(p);
    case PointField::kUint32: return load<std::uint32_t>(p);
    case PointField::kFloat32: return load<float>(p);
    default: return load<double>(p);
  }
}

// A field value as an integer T; NaN or out of range gives `fallback` (never undefined behaviour).
template <class T>
T to_integer(double v, T fallback) {
  if (!(v >= static_cast<double>(std::numeric_limits<T>::min()) && v <= static_cast<double>(std::numeric_limits<T>::max())))
    return fallback;
  return static_cast<T>(v);
}

}  // namespace

namespace {

// Everything of the message but the point data: the header, the layout above, is_dense.
PointCloud2 livox_layout(const PointFrame& frame, const std::string& frame_id) {
  PointCloud2 c;
  c.header.stamp = Time::from_seconds(frame.stamp);
  c.header.frame_id = frame_id;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(frame.points.size());
  c.fields = {{"x", 0, PointField::kFloat32, 1},         {"y", 4, PointField::kFloat32, 1},
              {"z", 8, PointField::kFloat32, 1},         {"intensity", 12, PointField::kFloat32, 1},
              {"tag", 16, PointField::kUint8, 1},        {"line", 17, PointField::kUint8, 1},
              {"timestamp", 18, PointField::kFloat64, 1}, {"label", 26, PointField::kInt32, 1}};
  c.point_step = kLivoxLabelledPointStep;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  return c;
}

// The frame's points in that layout: point_step bytes each at `p`.
void pack_points(const PointFrame& frame, char* p) {
  const double stamp_ns = frame.stamp * 1e9;
  for (const LidarPoint& q : frame.points) {
    store(p + 0, q.x);
    store(p + 4, q.y);
    store(p + 8, q.z);
    store(p + 12, q.intensity);
    store<std::uint8_t>(p + 16, 0);  // tag
    store(p + 17, q.line);
    store(p + 18, stamp_ns + 1e9 * static_cast<double>(q.dt));
    store(p + 26, q.label);
    p += kLivoxLabelledPointStep;
  }
}

}  // namespace

PointCloud2 to_point_cloud2(const PointFrame& frame, const std::string& frame_id) {
  PointCloud2 c = livox_layout(frame, frame_id);
  c.data.resize(static_cast<std::size_t>(c.row_step));
  pack_points(frame, c.data.data());
  return c;
}

PointCloud2Cdr::PointCloud2Cdr(const PointFrame& frame, const std::string& frame_id) : frame_(frame) {
  // Encoded without data, the message ends in the data's u32 length (0) and the is_dense byte;
  // the point bytes go between them and need no alignment (uint8[]).
  head_ = encode(livox_layout(frame, frame_id));
  head_.resize(head_.size() - 5);
}

std::size_t PointCloud2Cdr::size() const {
  return head_.size() + 4 + frame_.points.size() * kLivoxLabelledPointStep + 1;
}

void PointCloud2Cdr::write_to(char* out) const {
  std::memcpy(out, head_.data(), head_.size());
  out += head_.size();
  store(out, static_cast<std::uint32_t>(frame_.points.size() * kLivoxLabelledPointStep));
  pack_points(frame_, out + 4);
  store<std::uint8_t>(out + 4 + frame_.points.size() * kLivoxLabelledPointStep, 1);  // is_dense
}

PointFrame from_point_cloud2(const PointCloud2& cloud, std::size_t* dropped) {
  const std::string what = fmt::format("PointCloud2 ({})", cloud.header.frame_id);
  if (cloud.is_bigendian) throw FormatError(what + ": big-endian point data is not supported");
  const std::uint64_t n = static_cast<std::uint64_t>(cloud.width) * cloud.height;
  // Divided rather than multiplied: width x height x point_step can overflow 64 bits.
  const bool sizes_agree = n == 0 ? cloud.data.empty()
                                  : cloud.data.size() % n == 0 && cloud.data.size() / n == cloud.point_step;
  if (!sizes_agree)
    throw FormatError(fmt::format("{}: data holds {} bytes, not width {} x height {} x point_step {}", what,
                                  cloud.data.size(), cloud.width, cloud.height, cloud.point_step));
  auto find = [&](std::string_view name) -> std::optional<PointField> {
    for (const auto& f : cloud.fields) {
      if (f.name != name) continue;
      const std::uint32_t size = datatype_size(f.datatype);
      if (size == 0) throw FormatError(fmt::format("{}: field '{}' has unknown datatype {}", what, name, f.datatype));
      if (static_cast<std::uint64_t>(f.offset) + size > cloud.point_step)
        throw FormatError(fmt::format("{}: field '{}' at offset {} does not fit in point_step {}", what, name,
                                      f.offset, cloud.point_step));
      return f;
    }
    return std::nullopt;
  };
  const auto x = find("x"), y = find("y"), z = find("z");
  if (!x || !y || !z) throw FormatError(what + ": needs fields x, y and z");
  for (const auto& f : {*x, *y, *z})
    if (f.datatype != PointField::kFloat32) throw FormatError(fmt::format("{}: field '{}' must be FLOAT32", what, f.name));
  const auto intensity = find("intensity"), line = find("line"), label = find("label");
  const auto t_abs_ns = find("timestamp"), t_rel_ns = find("t"), t_rel_s = find("time");
  if (!t_abs_ns && !t_rel_ns && !t_rel_s)
    throw FormatError(what + ": no per-point time field ('timestamp', 't' or 'time')");

  PointFrame frame;
  frame.stamp = cloud.header.stamp.seconds();
  frame.points.reserve(static_cast<std::size_t>(n));
  std::size_t bad = 0;
  const double stamp_ns = static_cast<double>(cloud.header.stamp.sec) * 1e9 + cloud.header.stamp.nanosec;
  for (std::uint64_t i = 0; i < n; ++i) {
    const char* p = cloud.data.data() + i * cloud.point_step;
    LidarPoint q;
    q.x = load<float>(p + x->offset);
    q.y = load<float>(p + y->offset);
    q.z = load<float>(p + z->offset);
    if (intensity) q.intensity = static_cast<float>(load_as_double(p + intensity->offset, intensity->datatype));
    if (line) q.line = to_integer<std::uint8_t>(load_as_double(p + line->offset, line->datatype), 0);
    if (label) q.label = to_integer<std::int32_t>(load_as_double(p + label->offset, label->datatype), kLabelUnknown);
    double dt;
    if (t_abs_ns)
      dt = 1e-9 * (load_as_double(p + t_abs_ns->offset, t_abs_ns->datatype) - stamp_ns);
    else if (t_rel_ns)
      dt = 1e-9 * load_as_double(p + t_rel_ns->offset, t_rel_ns->datatype);
    else
      dt = load_as_double(p + t_rel_s->offset, t_rel_s->datatype);
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(dt)) {
      ++bad;
      continue;
    }
    q.dt = static_cast<float>(dt);
    frame.points.push_back(q);
  }
  if (dropped) *dropped = bad;
  return frame;
}

}  // namespace stepaside::formats::ros2
