#include "formats/map_server.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/temp_dir.hpp"
#include "formats/format_error.hpp"

namespace stepaside::formats {
namespace {

using ::testing::HasSubstr;

class MapServerTest : public testing::TempDirTest {
 protected:
  std::string error_of(const std::filesystem::path& p) {
    try {
      load_map(p);
    } catch (const FormatError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(MapServerTest, AsciiPgmTrinaryWithRowsFlipped) {
  // 3x2 image: top row black, white, mid-grey; bottom row white, white, black.
  write("m.pgm", "P2\n# comment\n3 2\n255\n0 255 128\n255 255 0\n");
  const auto grid = load_map(write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\n"));
  ASSERT_EQ(grid.width, 3);
  ASSERT_EQ(grid.height, 2);
  EXPECT_DOUBLE_EQ(grid.resolution, 0.1);
  EXPECT_EQ(grid.origin, Eigen::Vector2d(1.0, -2.0));
  // Image row 1 (bottom) is grid row 0.
  EXPECT_EQ(grid.at(0, 0), OccupancyGrid::kFree);
  EXPECT_EQ(grid.at(2, 0), OccupancyGrid::kOccupied);
  EXPECT_EQ(grid.at(0, 1), OccupancyGrid::kOccupied);
  EXPECT_EQ(grid.at(1, 1), OccupancyGrid::kFree);
  EXPECT_EQ(grid.at(2, 1), OccupancyGrid::kUnknown);  // p = 0.498: between the thresholds
}

TEST_F(MapServerTest, BinaryPgmAndNegate) {
  GrayImage img{2, 1, 255, {0, 255}};
  write_pgm(dir_ / "b.pgm", img);
  const auto grid = load_map(write("b.yaml", "image: b.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 1\n"));
  EXPECT_EQ(grid.at(0, 0), OccupancyGrid::kFree);      // black is free when negated
  EXPECT_EQ(grid.at(1, 0), OccupancyGrid::kOccupied);
}

TEST_F(MapServerTest, SixteenBitPgm) {
  write("w.pgm", std::string("P5 2 1 65535\n") + std::string("\x00\x00\xff\xff", 4));
  const auto grid = load_map(write("w.yaml", "image: w.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"));
  EXPECT_EQ(grid.at(0, 0), OccupancyGrid::kOccupied);
  EXPECT_EQ(grid.at(1, 0), OccupancyGrid::kFree);
}

TEST_F(MapServerTest, ErrorsNameTheFileAndTheProblem) {
  write("ok.pgm", "P2 1 1 255 0\n");
  EXPECT_THAT(error_of(write("a.yaml", "image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")),
              HasSubstr("a.yaml:1:8: image: map image"));
  EXPECT_THAT(error_of(write("b.yaml", "image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n")),
              HasSubstr("b.yaml:2:13: resolution: must be positive"));
  EXPECT_THAT(error_of(write("c.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0]\n")),
              HasSubstr("origin: expected a list of 3 numbers"));
  EXPECT_THAT(error_of(write("d.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nresolutoin: 2\n")),
              HasSubstr("d.yaml:4:1: resolutoin: unknown key"));
  EXPECT_THAT(error_of(write("e.yaml", "image: ok.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n")),
              HasSubstr("not supported"));
}

TEST_F(MapServerTest, MalformedImages) {
  auto err = [&](const std::string& bytes) {
    try {
      parse_pgm(bytes, "x.pgm");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(err("P6 1 1 255\n\x01\x02\x03"), HasSubstr("x.pgm:1: not a PGM image"));
  EXPECT_THAT(err("P5 4 4 255\n\x01\x02"), HasSubstr("truncated pixel data"));
  EXPECT_THAT(err("P2 2 2 255\n1 2\n3\n"), HasSubstr("x.pgm:4: unexpected end of file"));
  EXPECT_THAT(err("P2 1 1 100\n200\n"), HasSubstr("pixel 200 out of range"));
  EXPECT_THAT(err("P2 99999999 99999999 255\n"), HasSubstr("width 99999999 out of range"));
  EXPECT_THAT(err(""), HasSubstr("unexpected end of file"));
}

}  // namespace
}  // namespace stepaside::formats
