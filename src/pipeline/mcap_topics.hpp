#pragma once
// pipeline::McapTopics: what each Pipeline cycle saw and decided, as messages Foxglove's 3D
// panel draws without configuration (fixed frame: the map frame), on channels of an MCAP file that
// someone else owns (run.mcap of `stepaside sim` and of `stepaside replay`):
//
//   topic                       encoding / schema             what
//   /stepaside/tracks           json foxglove.SceneUpdate     each track: body (red at risk), id,
//                                                             velocity, predicted path with its 95 %
//                                                             ellipses (equations 4-5)
//   /stepaside/avoidance        json foxglove.SceneUpdate     the scored candidates (colour by Q,
//                                                             equation 8), x* and its path, x_g
//   /stepaside/plan             json foxglove.SceneUpdate     the band, the global path, the target
//   /stepaside/potential_field  json foxglove.Grid            U (equations 5-7, float32, capped at the
//                                                             infeasible threshold, blocks' max) while avoiding;
//                                                             an empty grid when avoidance ends
//   /stepaside/dynamic_points   json foxglove.PointCloud      the points the perception took for moving
//   /stepaside/state            cdr  std_msgs/msg/String      the behaviour state, as `stepaside node`
//                                                             publishes it ("AVOIDING", or
//                                                             "IDLE: stopped: <why>")
//
// Every SceneUpdate first deletes the topic's earlier entities, so what is shown is the cycle's.

#include <cstdint>
#include <string>
#include <string_view>

#include "formats/mcap_writer.hpp"
#include "pipeline/pipeline.hpp"

namespace stepaside::pipeline {

struct McapTopicsConfig {
  int max_candidates = 300;     ///< avoidance candidates drawn per cycle (the best Q first)
  double field_cell = 0.1;      ///< m; the field's cells are merged (max U) to about this size
  int ellipse_stride = 5;       ///< every n-th predicted step gets its 95 % ellipse

  template <class V>
  void visit(V& v) {
    v("max_candidates", max_candidates, "avoidance candidates drawn per cycle, the best Q first");
    v("field_cell", field_cell, "cell of the potential_field grid, m: blocks of the field's cells, each its highest U");
    v("ellipse_stride", ellipse_stride, "every n-th step of a predicted path is drawn with its 95 % ellipse");
  }
};

class McapTopics {
 public:
  /// Adds the schemas and channels above to `writer`, which must outlive this object; `frame` is
  /// the Pipeline's map frame as the file's transforms call it. Throws std::invalid_argument for
  /// max_candidates < 0, ellipse_stride < 1 or
  /// field_cell <= 0.
  McapTopics(formats::McapWriter& writer, std::string frame, McapTopicsConfig config = {});

  /// Whether `topic` is one of the topics above.
  static bool writes(std::string_view topic);

  /// The cycle `pipeline.diagnostics()` describes, stamped `stamp` (s on the file's clock).
  void write(const Pipeline& pipeline, double stamp);

 private:
  void write_json(std::uint16_t channel, double stamp, const std::string& json);

  formats::McapWriter& writer_;
  std::string frame_;
  McapTopicsConfig config_;
  std::uint16_t tracks_, avoidance_, plan_, field_, dynamic_points_, state_;
  bool field_shown_ = false;  ///< the last grid written was a field (not the empty one)
};

}  // namespace stepaside::pipeline
