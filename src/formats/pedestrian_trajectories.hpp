#pragma once
// Readers for recorded pedestrian trajectories (ETH/BIWI "EWAP" and UCY "Crowds by Example"),
// in the two layouts they are published in:
//
//   obsmat.txt    8 whitespace-separated columns: frame ped_id pos_x pos_z pos_y v_x v_z v_y
//                 (the original EWAP layout; pos_z and v_z are unused, metres and m/s)
//   Social-GAN /  4 columns: frame ped_id x y (tab-separated in the published files; any
//   Trajectron++  whitespace is accepted), metres
//
// Numbers may be written as floats ("780.0", "7.8000000e+02"); frame numbers and ids must be
// integral. Lines may end in CRLF; blank lines are skipped.
//
// Frame numbers count video frames, so seconds = frame * seconds_per_frame, with the period of
// the recording (not of the file's row spacing):
//   ETH seq_eth     1/15 s per frame: obsmat rows are 6 frames (0.4 s) apart; biwi_eth.txt rows
//                   are 10 frames apart, i.e. 0.667 s, not the 0.4 s often assumed (sgan#84)
//   ETH seq_hotel   1/25 s per frame (rows 10 frames = 0.4 s apart in both files)
//   UCY zara01      1/25 s per frame (rows 10 frames = 0.4 s apart in both files)

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "formats/format_error.hpp"

namespace stepaside::formats {

struct TrackPoint {
  std::int64_t frame = 0;                              ///< video frame number
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< ground plane, m
};

/// One person's recorded positions, in increasing frame order.
struct PedestrianTrack {
  std::int64_t id = 0;  ///< ped_id as in the file
  std::vector<TrackPoint> points;
};

enum class PedestrianFileFormat {
  kDetect,     ///< from the column count of the first non-blank line (8 or 4)
  kObsmat,     ///< 8 columns
  kFrameIdXY,  ///< 4 columns (Social-GAN / Trajectron++)
};

/// Malformed input; what() is "file:line: problem" (line 0 when the file cannot be opened).
class PedestrianFileError : public FormatError {
 public:
  PedestrianFileError(const std::string& file, int line, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// Tracks sorted by id. Every row must have the format's column count and finite numbers, and
/// each person's frames must strictly increase down the file.
std::vector<PedestrianTrack> parse_pedestrian_tracks(
    std::istream& in, const std::string& name,
    PedestrianFileFormat format = PedestrianFileFormat::kDetect);

/// parse_pedestrian_tracks() on a file; errors name `path`.
std::vector<PedestrianTrack> read_pedestrian_tracks(
    const std::string& path, PedestrianFileFormat format = PedestrianFileFormat::kDetect);

}  // namespace stepaside::formats
