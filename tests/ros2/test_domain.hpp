#pragma once
// A DDS domain no other test process on this host is using. ctest runs every test in a
// process of its own, two at a time, and a domain picked from the process id alone was
// sometimes picked by both: Cyclone DDS then failed to create the second participant ("failed
// to bind ... address in use"). Each domain of 100-149 has a lock file; the first one whose
// lock this process gets is its domain for as long as it runs (the lock goes with the process).
// The shell tests (tests/ros2/*.sh) take 150-229 the same way (test_domain.sh).

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace stepaside::ros2::test {

inline std::uint32_t test_domain() {
  static const std::uint32_t domain = [] {
    constexpr std::uint32_t kFirst = 100, kCount = 50;
    const auto start = static_cast<std::uint32_t>(::getpid()) % kCount;  // spread the search
    for (std::uint32_t i = 0; i < kCount; ++i) {
      const std::uint32_t d = kFirst + (start + i) % kCount;
      const std::string lock = (std::filesystem::temp_directory_path() /
                                ("stepaside-test-dds-domain-" + std::to_string(d) + ".lock")).string();
      const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the lock lasts
      ::close(fd);
    }
    throw std::runtime_error("no free DDS test domain in 100-149 (50 test processes at once?)");
  }();
  return domain;
}

}  // namespace stepaside::ros2::test
