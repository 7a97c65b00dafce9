#include "formats/lzf.hpp"

#include "formats/format_error.hpp"

namespace stepaside::formats {

namespace {

[[noreturn]] void corrupt(const std::string& what, std::size_t at) {
  throw FormatError("LZF: " + what + " at compressed byte " + std::to_string(at));
}

}  // namespace

std::string lzf_decompress(std::string_view in, std::size_t expected_size) {
  std::string out(expected_size, '\0');
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const std::size_t chunk = ip;
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (run > in.size() - ip) corrupt("literal run past the end of the input", chunk);
      if (run > expected_size - op) corrupt("literal run past the announced size", chunk);
      out.replace(op, run, in.substr(ip, run));
      ip += run;
      op += run;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in.size()) corrupt("back reference cut off", chunk);
      len += static_cast<unsigned char>(in[ip++]);
    }
    if (ip >= in.size()) corrupt("back reference cut off", chunk);
    const std::size_t offset = ((ctrl & 31u) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    len += 2;
    if (offset > op) corrupt("back reference before the start of the output", chunk);
    if (len > expected_size - op) corrupt("back reference past the announced size", chunk);
    // Byte by byte on purpose: source and destination overlap when offset < len.
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - offset];
  }
  if (op != expected_size) {
    throw FormatError("LZF: stream expands to " + std::to_string(op) + " bytes, " +
                      std::to_string(expected_size) + " announced");
  }
  return out;
}

}  // namespace stepaside::formats
