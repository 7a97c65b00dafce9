// Scenario YAML: any text gives a scenario or a FormatError, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "formats/format_error.hpp"
#include "sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    stepaside::sim::parse_scenario(std::string(reinterpret_cast<const char*>(data), size), "/nonexistent/fuzz.yaml");
  } catch (const stepaside::formats::FormatError&) {
  }
  return 0;
}
