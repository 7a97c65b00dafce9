#include "formats/pedestrian_trajectories.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <string_view>

namespace stepaside::formats {

PedestrianFileError::PedestrianFileError(const std::string& file, int line,
                                         const std::string& problem)
    : FormatError(file + ":" + std::to_string(line) + ": " + problem),
      file_(file),
      line_(line) {}

namespace {

// Columns of each layout (0-based) that hold what a track needs.
struct Layout {
  std::size_t columns;
  std::size_t x;
  std::size_t y;
  const char* description;
};
constexpr Layout kObsmat{8, 2, 4, "obsmat: frame ped_id pos_x pos_z pos_y v_x v_z v_y"};
constexpr Layout kFrameIdXY{4, 2, 3, "frame ped_id x y"};

std::vector<std::string_view> split_whitespace(std::string_view line) {
  constexpr std::string_view kSpace = " \t\r\v\f";
  std::vector<std::string_view> fields;
  std::size_t begin = line.find_first_not_of(kSpace);
  while (begin != std::string_view::npos) {
    const std::size_t end = std::min(line.find_first_of(kSpace, begin), line.size());
    fields.push_back(line.substr(begin, end - begin));
    begin = line.find_first_not_of(kSpace, end);
  }
  return fields;
}

class LineParser {
 public:
  LineParser(const std::string& name, int line) : name_(name), line_(line) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw PedestrianFileError(name_, line_, problem);
  }

  double number(std::string_view field, std::size_t column) const {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size())
      fail("column " + std::to_string(column + 1) + ": '" + std::string(field) +
           "' is not a number");
    if (!std::isfinite(value))
      fail("column " + std::to_string(column + 1) + ": '" + std::string(field) + "' is not finite");
    return value;
  }

  std::int64_t integer(double value, std::string_view field, const char* what) const {
    // 2^53: beyond it doubles no longer hold every integer.
    if (value != std::floor(value) || std::fabs(value) > 9007199254740992.0)
      fail(std::string(what) + " '" + std::string(field) + "' is not an integer");
    return static_cast<std::int64_t>(value);
  }

 private:
  const std::string& name_;
  int line_;
};

}  // namespace

std::vector<PedestrianTrack> parse_pedestrian_tracks(std::istream& in, const std::string& name,
                                                     PedestrianFileFormat format) {
  std::map<std::int64_t, PedestrianTrack> tracks;
  const Layout* layout = format == PedestrianFileFormat::kObsmat      ? &kObsmat
                         : format == PedestrianFileFormat::kFrameIdXY ? &kFrameIdXY
                                                                      : nullptr;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::vector<std::string_view> fields = split_whitespace(text);
    if (fields.empty()) continue;
    const LineParser parse(name, line);
    if (layout == nullptr) {
      if (fields.size() == kObsmat.columns) {
        layout = &kObsmat;
      } else if (fields.size() == kFrameIdXY.columns) {
        layout = &kFrameIdXY;
      } else {
        parse.fail("expected " + std::to_string(kObsmat.columns) + " columns (" +
                   kObsmat.description + ") or " + std::to_string(kFrameIdXY.columns) +
                   " columns (" + kFrameIdXY.description + "), found " +
                   std::to_string(fields.size()));
      }
    }
    if (fields.size() != layout->columns)
      parse.fail("expected " + std::to_string(layout->columns) + " columns (" +
                 layout->description + "), found " + std::to_string(fields.size()));
    // Every column must be a finite number, including the ones a track does not keep.
    std::vector<double> values(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) values[c] = parse.number(fields[c], c);

    const std::int64_t frame = parse.integer(values[0], fields[0], "frame");
    const std::int64_t id = parse.integer(values[1], fields[1], "ped_id");
    PedestrianTrack& track = tracks[id];
    track.id = id;
    if (!track.points.empty() && frame <= track.points.back().frame)
      parse.fail("frame " + std::to_string(frame) + " of person " + std::to_string(id) +
                 " does not come after its frame " + std::to_string(track.points.back().frame));
    track.points.push_back({frame, Eigen::Vector2d(values[layout->x], values[layout->y])});
  }
  if (in.bad()) throw PedestrianFileError(name, 0, "read error");

  std::vector<PedestrianTrack> sorted;
  sorted.reserve(tracks.size());
  for (auto& [id, track] : tracks) sorted.push_back(std::move(track));
  return sorted;
}

std::vector<PedestrianTrack> read_pedestrian_tracks(const std::string& path,
                                                    PedestrianFileFormat format) {
  std::ifstream in(path);
  if (!in) throw PedestrianFileError(path, 0, "cannot open file");
  return parse_pedestrian_tracks(in, path, format);
}

}  // namespace stepaside::formats
