#pragma once
// A small RAII layer over Cyclone DDS's C API, speaking ROS 2's conventions on the wire
// (rmw_cyclonedds_cpp; ../shared/reference/ros2-mcap.md section 1):
//   - DDS topic = "rt" + the absolute ROS name ("/cmd_vel" -> "rt/cmd_vel"),
//   - DDS type = <pkg>::msg::dds_::<Name>_ (the generated descriptors carry it),
//   - QoS set explicitly from ROS's profiles (Cyclone's own defaults differ from ROS's),
//   - the domain is ROS_DOMAIN_ID (Cyclone does not read it).
//
//   ros2::Participant p(ros2::domain_from_environment());
//   ros2::Writer<geometry_msgs_msg_dds__Twist_> cmd(p, geometry_msgs_msg_dds__Twist__desc, "/cmd_vel",
//                                                  ros2::QosProfile::default_profile());
//   cmd.write(twist);
//   ros2::Reader<sensor_msgs_msg_dds__Imu_> imu(p, sensor_msgs_msg_dds__Imu__desc, "/livox/imu",
//                                               ros2::QosProfile::sensor_data());
//   imu.take([&](const sensor_msgs_msg_dds__Imu_& m) { ... });
//   lidar.take_cdr([&](std::string_view cdr) { ... });  // the bytes, not deserialised
//
// Every failing DDS call throws DdsError naming the call, the topic and Cyclone's reason.

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace stepaside::ros2 {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The DDS topic name of an absolute ROS 2 topic name ("/a/b" -> "rt/a/b"). Throws
/// std::invalid_argument for a name ROS would reject (not absolute, empty tokens, characters
/// other than [A-Za-z0-9_/], a token starting with a digit, a trailing '/', over 256 bytes).
std::string dds_topic_name(std::string_view ros_name);

/// ROS_DOMAIN_ID when set (0..232), else 0 (RMW_DEFAULT_DOMAIN_ID). Throws
/// std::invalid_argument for a value that is not an integer in range.
std::uint32_t domain_from_environment();

/// A ROS 2 QoS profile (rmw/qos_profiles.h): history KEEP_LAST `depth`, volatile durability.
struct QosProfile {
  bool reliable = true;
  int depth = 10;

  /// rmw_qos_profile_sensor_data: best effort, depth 5. A best-effort reader matches every writer.
  static QosProfile sensor_data() { return {false, 5}; }
  /// rmw_qos_profile_default (create_publisher(topic, 10)): reliable, depth 10.
  static QosProfile default_profile() { return {true, 10}; }
  /// "sensor_data" or "default"; throws std::invalid_argument otherwise.
  static QosProfile from_name(std::string_view name);
};

/// Owns one DDS entity (deleting a participant deletes everything it created).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& o) noexcept : handle_(o.handle_) { o.handle_ = 0; }
  Entity& operator=(Entity&& o) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  dds_entity_t handle() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

class Participant {
 public:
  explicit Participant(std::uint32_t domain_id);
  dds_entity_t handle() const { return entity_.handle(); }
  std::uint32_t domain_id() const { return domain_id_; }

 private:
  Entity entity_;
  std::uint32_t domain_id_;
};

namespace detail {
/// Creates the topic `ros_name` (as "rt/...") and a reader or writer on it with `qos`.
dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t& type, std::string_view ros_name);
dds_entity_t create_endpoint(const Participant& p, dds_entity_t topic, const QosProfile& qos, bool writer,
                             std::string_view ros_name);
/// Throws DdsError for a negative return code.
void check(dds_return_t rc, std::string_view call, std::string_view topic);
/// Takes up to `max` loaned samples; returns their count (0 when none).
int take(dds_entity_t reader, void** samples, dds_sample_info_t* infos, int max, std::string_view topic);
void return_loan(dds_entity_t reader, void** samples, int n);
/// Takes every sample as it came off the wire (dds_takecdr) and calls `f` with its CDR bytes,
/// encapsulation header included; returns how many.
std::size_t take_cdr(dds_entity_t reader, std::string_view topic, const std::function<void(std::string_view)>& f);
}  // namespace detail

/// A DataWriter of the generated type T (its descriptor must describe T).
template <class T>
class Writer {
 public:
  Writer(const Participant& p, const dds_topic_descriptor_t& type, std::string ros_name, const QosProfile& qos)
      : name_(std::move(ros_name)),
        topic_(detail::create_topic(p, type, name_)),
        writer_(detail::create_endpoint(p, topic_.handle(), qos, true, name_)) {}

  void write(const T& sample) { detail::check(dds_write(writer_.handle(), &sample), "dds_write", name_); }
  /// How many readers currently match (discovery is asynchronous).
  std::uint32_t matched() const {
    dds_publication_matched_status_t s{};
    detail::check(dds_get_publication_matched_status(writer_.handle(), &s), "dds_get_publication_matched_status",
                  name_);
    return s.current_count;
  }
  const std::string& topic() const { return name_; }

 private:
  std::string name_;
  Entity topic_, writer_;
};

/// A DataReader of the generated type T.
template <class T>
class Reader {
 public:
  Reader(const Participant& p, const dds_topic_descriptor_t& type, std::string ros_name, const QosProfile& qos)
      : name_(std::move(ros_name)),
        topic_(detail::create_topic(p, type, name_)),
        reader_(detail::create_endpoint(p, topic_.handle(), qos, false, name_)) {}

  /// Calls `f(const T&)` for every sample received since the last take, oldest first; returns
  /// how many. The samples are Cyclone's (loaned) and valid only during the call.
  template <class F>
  std::size_t take(F&& f) {
    constexpr int kBatch = 16;
    std::size_t count = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const int n = detail::take(reader_.handle(), samples, infos, kBatch, name_);
      if (n <= 0) return count;
      struct Loan {  // returned even when f throws
        dds_entity_t r;
        void** s;
        int n;
        ~Loan() { detail::return_loan(r, s, n); }
      } loan{reader_.handle(), samples, n};
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          f(*static_cast<const T*>(samples[i]));
          ++count;
        }
      if (n < kBatch) return count;
    }
  }
  /// As take(), but `f(std::string_view cdr)` gets each sample's serialised bytes (XCDR1 with
  /// the 4-byte encapsulation header, as in a bag) instead of Cyclone's deserialised T. For
  /// types with long sequences of structs (Livox CustomMsg), where Cyclone's field-by-field
  /// deserialisation and freeing cost more than decoding the bytes in one pass ourselves.
  template <class F>
  std::size_t take_cdr(F&& f) {
    return detail::take_cdr(reader_.handle(), name_, f);
  }
  dds_entity_t handle() const { return reader_.handle(); }
  const std::string& topic() const { return name_; }

 private:
  std::string name_;
  Entity topic_, reader_;
};

/// Blocks until one of the attached readers has data, or a timeout.
class WaitSet {
 public:
  explicit WaitSet(const Participant& p);
  void attach(dds_entity_t reader);
  /// True when some reader has data; false on timeout.
  bool wait(std::chrono::nanoseconds timeout);

 private:
  Entity waitset_;
  std::vector<Entity> conditions_;
};

}  // namespace stepaside::ros2
