#include "formats/pedestrian_trajectories.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace stepaside::formats {
namespace {

std::vector<PedestrianTrack> parse(const std::string& text,
                                   PedestrianFileFormat format = PedestrianFileFormat::kDetect) {
  std::istringstream in(text);
  return parse_pedestrian_tracks(in, "peds.txt", format);
}

// The message of the error parsing `text` throws (empty if none).
std::string error_of(const std::string& text,
                     PedestrianFileFormat format = PedestrianFileFormat::kDetect) {
  try {
    parse(text, format);
  } catch (const PedestrianFileError& e) {
    return e.what();
  }
  return "";
}

TEST(PedestrianTrajectories, ReadsObsmat) {
  // EWAP layout, CRLF line ends, a blank line, two people interleaved.
  const auto tracks = parse(
      "   7.8000000e+02   1.0000000e+00   8.4568443e+00   0.0000000e+00   3.5880664e+00"
      "   1.6717144e+00   0.0000000e+00   1.7629183e-01\r\n"
      "   7.8000000e+02   2.0000000e+00  -1.5e+00   0.0   2.0   0.1   0.0   0.2\r\n"
      "\r\n"
      "   7.8600000e+02   1.0000000e+00   9.1255301e+00   0.0000000e+00   3.6585832e+00"
      "   1.6628772e+00   0.0000000e+00   3.2672255e-01\r\n");
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  ASSERT_EQ(tracks[0].points.size(), 2u);
  EXPECT_EQ(tracks[0].points[0].frame, 780);
  EXPECT_EQ(tracks[0].points[0].position, Eigen::Vector2d(8.4568443, 3.5880664));  // x, y
  EXPECT_EQ(tracks[0].points[1].frame, 786);
  EXPECT_EQ(tracks[0].points[1].position, Eigen::Vector2d(9.1255301, 3.6585832));
  EXPECT_EQ(tracks[1].id, 2);
  ASSERT_EQ(tracks[1].points.size(), 1u);
  EXPECT_EQ(tracks[1].points[0].position, Eigen::Vector2d(-1.5, 2.0));
}

TEST(PedestrianTrajectories, ReadsFrameIdXY) {
  const auto tracks = parse("780\t1.0\t8.46\t3.59\n790.0\t1.0\t9.57\t3.79\n790\t3.0\t1\t-2\n\n");
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  ASSERT_EQ(tracks[0].points.size(), 2u);
  EXPECT_EQ(tracks[0].points[1].frame, 790);
  EXPECT_EQ(tracks[0].points[1].position, Eigen::Vector2d(9.57, 3.79));
  EXPECT_EQ(tracks[1].id, 3);
  EXPECT_EQ(tracks[1].points[0].position, Eigen::Vector2d(1, -2));
}

TEST(PedestrianTrajectories, TracksAreSortedById) {
  const auto tracks = parse("1 9 0 0\n1 2 0 0\n1 5 0 0\n");
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].id, 2);
  EXPECT_EQ(tracks[1].id, 5);
  EXPECT_EQ(tracks[2].id, 9);
}

TEST(PedestrianTrajectories, EmptyInputHasNoTracks) {
  EXPECT_TRUE(parse("").empty());
  EXPECT_TRUE(parse("\n \t\r\n").empty());
}

TEST(PedestrianTrajectories, RejectsMalformedLinesNamingFileAndLine) {
  struct Case {
    std::string text;
    std::string expected;  // a piece of the message
  };
  const Case cases[] = {
      {"1 1 0 0\n\n1 2 0\n", "peds.txt:3: expected 4 columns"},
      {"1 1 0 0 0 0 0\n", "peds.txt:1: expected 8 columns"},
      {"1 1 0 0 0 0 0 0\n2 1 0 0\n", "peds.txt:2: expected 8 columns"},
      {"1 1 0 0\n2 1 x 0\n", "peds.txt:2: column 3: 'x' is not a number"},
      {"1 1 0 0\n2 1 0 1.5m\n", "peds.txt:2: column 4: '1.5m' is not a number"},
      {"1 1 nan 0\n", "peds.txt:1: column 3: 'nan' is not finite"},
      {"1 1 0 -inf\n", "peds.txt:1: column 4: '-inf' is not finite"},
      {"1 1 0 0 0 0 0 inf\n", "peds.txt:1: column 8: 'inf' is not finite"},  // unused column
      {"1.5 1 0 0\n", "peds.txt:1: frame '1.5' is not an integer"},
      {"1 2.5 0 0\n", "peds.txt:1: ped_id '2.5' is not an integer"},
      {"10 1 0 0\n20 2 0 0\n10 1 1 1\n", "peds.txt:3: frame 10 of person 1 does not come after"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "input:\n"
                                                           << c.text << "message: " << message;
  }
}

TEST(PedestrianTrajectories, ExplicitFormatIsEnforced) {
  EXPECT_NE(error_of("1 1 0 0\n", PedestrianFileFormat::kObsmat).find("peds.txt:1: expected 8"),
            std::string::npos);
  EXPECT_NE(error_of("1 1 0 0 0 0 0 0\n", PedestrianFileFormat::kFrameIdXY)
                .find("peds.txt:1: expected 4"),
            std::string::npos);
}

TEST(PedestrianTrajectories, FileErrorsNameThePath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "stepaside_pedestrians_test.txt").string();
  {
    std::ofstream out(path);
    out << "780\t1.0\t8.46\t3.59\n790\t1.0\tabc\t3.79\n";
  }
  try {
    read_pedestrian_tracks(path);
    ADD_FAILURE() << "no error";
  } catch (const PedestrianFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":2: ", 0), 0u) << e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 2);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_pedestrian_tracks(path), PedestrianFileError);  // gone: cannot open
}

// Median speed over consecutive samples of every track, frames converted with the period.
double median_step_speed(const std::vector<PedestrianTrack>& tracks, double seconds_per_frame) {
  std::vector<double> speeds;
  for (const PedestrianTrack& track : tracks)
    for (std::size_t k = 1; k < track.points.size(); ++k)
      speeds.push_back((track.points[k].position - track.points[k - 1].position).norm() /
                       ((track.points[k].frame - track.points[k - 1].frame) * seconds_per_frame));
  std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
  return speeds[speeds.size() / 2];
}

TEST(PedestrianTrajectories, RealEthRecordingWalksAtHumanSpeed) {
  const std::filesystem::path dir =
      std::filesystem::path(STEPASIDE_SHARED_DIR) / "data/pedestrians/eth";
  if (!std::filesystem::exists(dir / "obsmat.txt"))
    GTEST_SKIP() << "no ETH recording at " << dir << " (set STEPASIDE_SHARED_DIR)";
  // ETH seq_eth: 0.4 s per 6 frames (annotated at 2.5 fps, info.txt).
  constexpr double kEthSecondsPerFrame = 0.4 / 6.0;
  const auto obsmat = read_pedestrian_tracks((dir / "obsmat.txt").string());
  EXPECT_EQ(obsmat.size(), 360u);
  EXPECT_NEAR(median_step_speed(obsmat, kEthSecondsPerFrame), 1.5, 0.1);
  // The Social-GAN file resamples the same walks every 10 frames: same period per frame,
  // same speed, although its rows are 0.667 s apart rather than the 0.4 s often assumed.
  const auto sgan = read_pedestrian_tracks((dir / "biwi_eth.txt").string());
  EXPECT_NEAR(median_step_speed(sgan, kEthSecondsPerFrame), 1.5, 0.1);
}

}  // namespace
}  // namespace stepaside::formats
