#include "ros2/dds.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <memory>
#include <string>

namespace stepaside::ros2 {

std::string dds_topic_name(std::string_view name) {
  auto bad = [&](std::string_view why) {
    return std::invalid_argument(fmt::format("topic '{}': {}", name, why));
  };
  if (name.empty() || name.front() != '/') throw bad("must be absolute (start with '/')");
  if (name.size() > 1 && name.back() == '/') throw bad("must not end with '/'");
  if (name.size() + 2 > 256) throw bad("longer than DDS's 256 characters");
  bool token_start = true;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c == '/') {
      if (token_start) throw bad("empty name token ('//')");
      token_start = true;
      continue;
    }
    if (!std::isalnum(c) && c != '_') throw bad(fmt::format("character '{}' is not allowed", name[i]));
    if (token_start && std::isdigit(c)) throw bad("a name token must not start with a digit");
    token_start = false;
  }
  if (name.size() == 1) throw bad("the root '/' is not a topic");
  return "rt" + std::string(name);
}

std::uint32_t domain_from_environment() {
  const char* v = std::getenv("ROS_DOMAIN_ID");
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const long id = std::strtol(v, &end, 10);
  // 232 is the largest id whose RTPS ports (7400 + 250 d + ...) stay below 65535.
  if (*end != '\0' || id < 0 || id > 232)
    throw std::invalid_argument(fmt::format("ROS_DOMAIN_ID='{}' is not a domain id (0..232)", v));
  return static_cast<std::uint32_t>(id);
}

QosProfile QosProfile::from_name(std::string_view name) {
  if (name == "sensor_data") return sensor_data();
  if (name == "default") return default_profile();
  throw std::invalid_argument(fmt::format("QoS profile '{}' is not sensor_data or default", name));
}

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = o.handle_;
    o.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

namespace detail {

void check(dds_return_t rc, std::string_view call, std::string_view topic) {
  if (rc < 0) throw DdsError(fmt::format("{} ({}): {}", call, topic, dds_strretcode(rc)));
}

dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t& type, std::string_view ros_name) {
  const std::string dds_name = dds_topic_name(ros_name);
  const dds_entity_t t = dds_create_topic(p.handle(), &type, dds_name.c_str(), nullptr, nullptr);
  check(t, "dds_create_topic", ros_name);
  return t;
}

dds_entity_t create_endpoint(const Participant& p, dds_entity_t topic, const QosProfile& profile, bool writer,
                             std::string_view ros_name) {
  if (profile.depth < 1) throw std::invalid_argument(fmt::format("topic '{}': QoS depth must be >= 1", ros_name));
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(dds_create_qos(), dds_delete_qos);
  // As rmw_cyclonedds's create_readwrite_qos: RELIABLE blocks at most forever, BEST_EFFORT is
  // plain; KEEP_LAST depth; VOLATILE; no autodispose (ROS topics are keyless); XCDR1 only.
  if (profile.reliable)
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  else
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.depth);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  if (writer) dds_qset_writer_data_lifecycle(qos.get(), false);
  const dds_entity_t e = writer ? dds_create_writer(p.handle(), topic, qos.get(), nullptr)
                                : dds_create_reader(p.handle(), topic, qos.get(), nullptr);
  check(e, writer ? "dds_create_writer" : "dds_create_reader", ros_name);
  return e;
}

int take(dds_entity_t reader, void** samples, dds_sample_info_t* infos, int max, std::string_view topic) {
  const dds_return_t n = dds_take(reader, samples, infos, static_cast<size_t>(max), static_cast<uint32_t>(max));
  check(n, "dds_take", topic);
  return n;
}

void return_loan(dds_entity_t reader, void** samples, int n) {
  if (n > 0) dds_return_loan(reader, samples, n);
}

std::size_t take_cdr(dds_entity_t reader, std::string_view topic, const std::function<void(std::string_view)>& f) {
  constexpr std::uint32_t kBatch = 16;
  std::size_t count = 0;
  for (;;) {
    ddsi_serdata* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_takecdr(reader, samples, kBatch, infos, DDS_ANY_STATE);
    check(n, "dds_takecdr", topic);
    if (n <= 0) return count;
    struct Refs {  // released even when f throws
      ddsi_serdata** s;
      dds_return_t n;
      ~Refs() {
        for (dds_return_t i = 0; i < n; ++i)
          if (s[i]) ddsi_serdata_unref(s[i]);
      }
    } refs{samples, n};
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || !samples[i]) continue;
      // A view of the serialised form; Cyclone's own serdata holds it in one piece.
      const std::uint32_t size = ddsi_serdata_size(samples[i]);
      ddsrt_iovec_t iov;
      ddsi_serdata* held = ddsi_serdata_to_ser_ref(samples[i], 0, size, &iov);
      struct View {
        ddsi_serdata* d;
        const ddsrt_iovec_t* iov;
        ~View() { ddsi_serdata_to_ser_unref(d, iov); }
      } view{held, &iov};
      if (iov.iov_len >= size) {
        f(std::string_view(static_cast<const char*>(iov.iov_base), size));
      } else {  // a serdata kept in pieces: copy it out whole
        std::string copy(size, '\0');
        ddsi_serdata_to_ser(samples[i], 0, size, copy.data());
        f(copy);
      }
      ++count;
    }
    if (n < static_cast<dds_return_t>(kBatch)) return count;
  }
}

}  // namespace detail

Participant::Participant(std::uint32_t domain_id) : domain_id_(domain_id) {
  const dds_entity_t p = dds_create_participant(domain_id, nullptr, nullptr);
  detail::check(p, "dds_create_participant", fmt::format("domain {}", domain_id));
  entity_ = Entity(p);
}

WaitSet::WaitSet(const Participant& p) {
  const dds_entity_t ws = dds_create_waitset(p.handle());
  detail::check(ws, "dds_create_waitset", "");
  waitset_ = Entity(ws);
}

void WaitSet::attach(dds_entity_t reader) {
  const dds_entity_t c = dds_create_readcondition(reader, DDS_ANY_STATE);
  detail::check(c, "dds_create_readcondition", "");
  conditions_.emplace_back(c);
  detail::check(dds_waitset_attach(waitset_.handle(), c, 0), "dds_waitset_attach", "");
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_.handle(), nullptr, 0, std::max<dds_duration_t>(0, timeout.count()));
  detail::check(n, "dds_waitset_wait", "");
  return n > 0;
}

}  // namespace stepaside::ros2
