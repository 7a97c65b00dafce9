// Recorded pedestrian trajectories (obsmat / Social-GAN txt).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "formats/pedestrian_trajectories.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    stepaside::formats::parse_pedestrian_tracks(in, "fuzz.txt");
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
