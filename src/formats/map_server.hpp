#pragma once
// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh,
// free_thresh, mode) next to a PGM image (P2 ascii or P5 binary, 8 or 16 bit).
// The conversion follows map_server's "trinary" mode: with negate = 0 a pixel value v of max M
// has occupancy p = (M - v) / M; p > occupied_thresh is occupied, p < free_thresh is free,
// anything between is unknown. Image row 0 is the top of the map (largest y).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/occupancy_grid.hpp"

namespace stepaside::formats {

struct GrayImage {
  int width = 0, height = 0;
  int max_value = 255;
  std::vector<std::uint16_t> pixels;  ///< row-major, row 0 at the top
};

/// Parses a PGM image from memory; `name` is used in error messages.
GrayImage parse_pgm(const std::string& bytes, const std::string& name);
GrayImage read_pgm(const std::filesystem::path& path);
void write_pgm(const std::filesystem::path& path, const GrayImage& image);  ///< binary P5

/// Loads a map_server YAML and its image. Errors name the file and the offending key or line.
OccupancyGrid load_map(const std::filesystem::path& yaml_path);

}  // namespace stepaside::formats
