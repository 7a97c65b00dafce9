#include "perception/ever_free_map.hpp"

#include <gtest/gtest.h>

namespace stepaside::perception {
namespace {

// Hand-built voxel histories: voxels are set directly, frame by frame, and the rules applied.
// Voxel (4, 4, 4) is the one under test; its neighbourhood lies within block (0, 0, 0).
class History {
 public:
  explicit History(const EverFreeConfig& cfg) : ever_free_(map_, cfg) {
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) blocks_.push_back(&map_.blocks().get_or_allocate({x, y, z}));
  }
  /// Marks the cube [lo, hi]^3 observed and free.
  void observe_free(int lo, int hi) {
    for (int x = lo; x <= hi; ++x)
      for (int y = lo; y <= hi; ++y)
        for (int z = lo; z <= hi; ++z) set({x, y, z}, 0.4f, 1);
  }
  /// The cube [0, 9]^3 observed free through frames 0-9: kCenter is ever-free from frame 5.
  void free_through_frame_9() {
    observe_free(0, 9);
    for (int f = 0; f < 10; ++f) update(f);
  }
  void set(const VoxelIndex& v, float tsdf, std::uint16_t weight) {
    at(v).tsdf = tsdf;
    at(v).weight = weight;
  }
  void hit(const VoxelIndex& v, int frame) {
    Block& b = block(v);
    b.prepare_stamps(frame);
    at(v).last_hit = b.stamp(frame);
  }
  int last_hit(const VoxelIndex& v) { return block(v).frame_of(at(v).last_hit); }
  void update(int frame) { ever_free_.update(blocks_, frame); }
  /// Updates only the block holding `v`: the others are not touched in that frame.
  void update_block_of(const VoxelIndex& v, int frame) { ever_free_.update({&block(v)}, frame); }
  bool ever_free(const VoxelIndex& v) { return at(v).ever_free; }
  Voxel& at(const VoxelIndex& v) { return *map_.voxel(v); }
  Block& block(const VoxelIndex& v) { return *map_.blocks().find(map_.blocks().block_of(v)); }
  TsdfMap& map() { return map_; }
  EverFreeMap& ever_free_map() { return ever_free_; }

 private:
  TsdfMap map_;
  EverFreeMap ever_free_;
  std::vector<Block*> blocks_;
};

const VoxelIndex kCenter(4, 4, 4);

TEST(EverFreeMap, BecomesEverFreeAfterTheBurnInPeriod) {
  History h({});  // burn-in 5 frames
  h.observe_free(0, 9);
  for (int f = 0; f < 5; ++f) {
    h.update(f);
    EXPECT_FALSE(h.ever_free(kCenter)) << f;
  }
  h.update(5);
  EXPECT_TRUE(h.ever_free(kCenter));
  // A voxel at the edge of the observed region has unknown neighbours: never ever-free.
  for (int f = 6; f < 20; ++f) h.update(f);
  EXPECT_FALSE(h.ever_free({0, 4, 4}));
  EXPECT_TRUE(h.ever_free({1, 4, 4}));
}

struct VetoCase {
  int connectivity;
  VoxelIndex occupied;  // relative to kCenter
  bool vetoed;
};

class NeighborVeto : public testing::TestWithParam<VetoCase> {};

TEST_P(NeighborVeto, OccupiedNeighborsInTheNeighborhoodVeto) {
  EverFreeConfig cfg;
  cfg.neighbor_connectivity = GetParam().connectivity;
  History h(cfg);
  h.observe_free(0, 9);
  h.set(kCenter + GetParam().occupied, 0.1f, 1);  // a surface next to it (TSDF below 0.3)
  for (int f = 0; f < 10; ++f) h.update(f);
  EXPECT_EQ(h.ever_free(kCenter), !GetParam().vetoed);
}

INSTANTIATE_TEST_SUITE_P(Connectivity, NeighborVeto,
                         testing::Values(VetoCase{6, {1, 0, 0}, true}, VetoCase{6, {1, 1, 0}, false},
                                         VetoCase{18, {1, 1, 0}, true}, VetoCase{18, {1, 1, 1}, false},
                                         VetoCase{26, {1, 1, 1}, true}, VetoCase{26, {0, -1, 1}, true},
                                         VetoCase{26, {2, 0, 0}, false}));

TEST(EverFreeMap, UnknownNeighborVetoesUntilItHasBeenFreeForTheBurnIn) {
  History h({});
  h.observe_free(0, 9);
  h.set({5, 5, 3}, 0.f, 0);  // never observed
  for (int f = 0; f < 10; ++f) h.update(f);
  EXPECT_FALSE(h.ever_free(kCenter));
  h.set({5, 5, 3}, 0.4f, 1);  // first seen (free) at frame 10: its burn-in starts then
  for (int f = 10; f < 15; ++f) {
    h.update(f);
    EXPECT_FALSE(h.ever_free(kCenter)) << f;
  }
  h.update(15);
  EXPECT_TRUE(h.ever_free(kCenter));
}

TEST(EverFreeMap, NeighborAcrossABlockFaceCounts) {
  History h({});
  const VoxelIndex edge(7, 4, 4);  // its +x neighbours are in block (1, 0, 0)
  h.observe_free(3, 9);
  h.set({8, 5, 5}, 0.1f, 1);
  for (int f = 0; f < 10; ++f) h.update(f);
  EXPECT_FALSE(h.ever_free(edge));
  EXPECT_TRUE(h.ever_free({5, 4, 4}));
}

// counter_to_reset consecutive occupied frames (gaps up to the temporal buffer allowed) clear
// the voxel and its neighbours; other voxels keep the flag.
TEST(EverFreeMap, LongOccupancyUnfreesTheVoxelAndItsNeighbors) {
  EverFreeConfig cfg;
  cfg.counter_to_reset = 4;
  History h(cfg);
  h.free_through_frame_9();
  ASSERT_TRUE(h.ever_free(kCenter));
  for (int f = 10; f < 13; ++f) {
    h.hit(kCenter, f);
    h.update(f);
    EXPECT_TRUE(h.ever_free(kCenter)) << f;
    EXPECT_EQ(h.at(kCenter).occ_counter, f - 9);
  }
  h.hit(kCenter, 13);
  h.update(13);
  EXPECT_FALSE(h.ever_free(kCenter));
  EXPECT_FALSE(h.ever_free(kCenter + VoxelIndex(1, 1, 1)));
  EXPECT_FALSE(h.ever_free(kCenter + VoxelIndex(-1, 0, 0)));
  EXPECT_TRUE(h.ever_free(kCenter + VoxelIndex(2, 0, 0)));
  // Once the space is free again it takes a new burn-in, counted from the last occupied frame.
  for (int f = 14; f < 18; ++f) {
    h.update(f);
    EXPECT_FALSE(h.ever_free(kCenter)) << f;
    EXPECT_FALSE(h.ever_free(kCenter + VoxelIndex(1, 1, 1))) << f;
  }
  h.update(18);
  EXPECT_TRUE(h.ever_free(kCenter));
  EXPECT_TRUE(h.ever_free(kCenter + VoxelIndex(1, 1, 1)));
}

TEST(EverFreeMap, TemporalBufferBridgesShortGapsOnly) {
  EverFreeConfig cfg;
  cfg.counter_to_reset = 4;  // temporal buffer 2 frames
  for (const int every : {2, 3}) {
    History h(cfg);
    h.free_through_frame_9();
    for (int f = 10; f < 40; ++f) {
      if ((f - 10) % every == 0) h.hit(kCenter, f);
      h.update(f);
    }
    if (every == 2) {
      EXPECT_FALSE(h.ever_free(kCenter)) << "hits two frames apart are consecutive";
    } else {
      EXPECT_TRUE(h.ever_free(kCenter)) << "hits three frames apart restart the count";
      EXPECT_EQ(h.at(kCenter).occ_counter, 1);
    }
  }
}

TEST(EverFreeMap, TsdfOccupancyCountsLikeHits) {
  EverFreeConfig cfg;
  cfg.counter_to_reset = 4;
  History h(cfg);
  h.free_through_frame_9();
  h.set(kCenter, 0.2f, 5);  // a surface appeared and stays
  for (int f = 10; f < 14; ++f) h.update(f);
  EXPECT_FALSE(h.ever_free(kCenter));
}

// update() skips the ever-free pass over blocks in which no voxel can gain the flag; the
// block's has_ever_free_candidates must say so exactly: during the burn-in none can, at its end
// they can, once all are ever-free none can, and after un-freeing the freed ones can again.
TEST(EverFreeMap, KnowsWhichBlocksMayGainEverFreeVoxels) {
  EverFreeConfig cfg;
  cfg.counter_to_reset = 4;
  History h(cfg);
  h.observe_free(-8, 15);  // all 27 blocks, so block (0, 0, 0) has every neighbour observed
  const Block& b = *h.map().blocks().find({0, 0, 0});
  for (int f = 0; f < 5; ++f) {
    h.update(f);
    EXPECT_FALSE(b.has_ever_free_candidates) << "burn-in, frame " << f;
  }
  h.update(5);
  EXPECT_TRUE(b.has_ever_free_candidates);
  EXPECT_TRUE(h.ever_free({0, 0, 0}));
  EXPECT_TRUE(h.ever_free({7, 7, 7}));
  h.update(6);
  EXPECT_FALSE(b.has_ever_free_candidates) << "all ever-free";
  for (int f = 7; f < 11; ++f) {
    h.hit(kCenter, f);
    h.update(f);
  }
  EXPECT_FALSE(h.ever_free(kCenter + VoxelIndex(1, 0, 0)));  // un-freed with kCenter in frame 10
  h.update(11);
  EXPECT_TRUE(b.has_ever_free_candidates) << "the un-freed voxels are free and may regain the flag";
  for (int f = 12; f < 16; ++f) h.update(f);
  EXPECT_TRUE(h.ever_free(kCenter));  // free since frame 10 plus the burn-in
  EXPECT_TRUE(h.ever_free(kCenter + VoxelIndex(1, 0, 0)));
  h.update(16);
  EXPECT_FALSE(b.has_ever_free_candidates);
}

// A block whose voxels all wait on a neighbour is not tested again before that neighbour can
// have been free for the burn-in, and gains its flags exactly then.
TEST(EverFreeMap, KnowsWhenABlockCanNextGainEverFreeVoxels) {
  History h({});  // burn-in 5 frames
  h.observe_free(-8, 15);
  const Block& b = *h.map().blocks().find({0, 0, 0});
  h.set(kCenter, 0.1f, 1);  // a surface through frame 6, then gone
  for (int f = 0; f < 7; ++f) h.update(f);
  // Last tested in frame 5 (the others had been waiting on the first observation, frame 0),
  // when kCenter was occupied: nothing can change before frame 10.
  EXPECT_EQ(b.ever_free_recheck_frame, 10);
  h.set(kCenter, 0.4f, 1);
  for (int f = 7; f < 11; ++f) {
    h.update(f);
    EXPECT_FALSE(h.ever_free(kCenter + VoxelIndex(1, 0, 0))) << f;
  }
  EXPECT_EQ(b.ever_free_recheck_frame, 11) << "tested in frame 10: occupied in frame 6";
  h.update(11);
  EXPECT_TRUE(h.ever_free(kCenter));
  EXPECT_TRUE(h.ever_free(kCenter + VoxelIndex(1, 0, 0)));
}

PosedCloud points_at(const std::vector<Eigen::Vector3f>& points) {
  PosedCloud c;
  c.points = points;
  c.origins.assign(points.size(), Eigen::Vector3f(-3.f, 0.9f, 0.9f));
  return c;
}

// Detection of frame k uses the flags left by frames < k: the voxel that would become ever-free
// in frame 5 does not make frame 5's point dynamic, and that point (occupancy) keeps it from
// becoming ever-free then.
TEST(EverFreeMap, DetectionJudgesAFrameAgainstEarlierFramesOnly) {
  History h({});
  h.observe_free(0, 9);
  for (int f = 0; f < 5; ++f) h.update(f);
  const Eigen::Vector3f centre = voxel_center(kCenter, 0.2f);
  VoxelHits hits = h.ever_free_map().detect(points_at({centre}), 5);
  ASSERT_EQ(hits.voxels.size(), 1u);
  EXPECT_EQ(hits.voxels[0], kCenter);
  EXPECT_EQ(hits.ever_free[0], 0);
  h.update(5);
  EXPECT_FALSE(h.ever_free(kCenter));
  for (int f = 6; f < 10; ++f) h.update(f);
  EXPECT_FALSE(h.ever_free(kCenter));  // its burn-in restarted at the hit of frame 5
  h.update(10);
  EXPECT_TRUE(h.ever_free(kCenter));

  // Two points in the ever-free voxel, one in a free but not ever-free one, one in space never
  // reached by a ray, one too close to the sensor.
  const std::vector<Eigen::Vector3f> pts = {centre, centre + Eigen::Vector3f(0.05f, 0.f, 0),
                                            voxel_center({0, 4, 4}, 0.2f), Eigen::Vector3f(9.f, 9.f, 9.f),
                                            Eigen::Vector3f(-2.8f, 0.9f, 0.9f)};
  hits = h.ever_free_map().detect(points_at(pts), 11);
  ASSERT_EQ(hits.voxels.size(), 2u);
  EXPECT_EQ(hits.point_voxel[0], hits.point_voxel[1]);
  EXPECT_EQ(hits.ever_free[static_cast<std::size_t>(hits.point_voxel[0])], 1);
  EXPECT_EQ(hits.ever_free[static_cast<std::size_t>(hits.point_voxel[2])], 0);
  EXPECT_EQ(hits.point_voxel[3], -1);
  EXPECT_EQ(hits.point_voxel[4], -1);
  EXPECT_EQ(h.last_hit(kCenter), 11);
}

// A voxel occupied for only a few frames is young at detection (a body walking through space
// no ray ever showed free); one occupied for young_occupied_frames or more is not (a surface),
// nor is one free before the frame (that one may be ever-free instead).
TEST(EverFreeMap, DetectionTellsYoungOccupancyFromOld) {
  EverFreeConfig cfg;
  cfg.young_occupied_frames = 4;
  History h(cfg);
  h.observe_free(0, 9);
  const VoxelIndex body(4, 4, 6), free_one(4, 4, 2);
  const Eigen::Vector3f at_body = voxel_center(body, 0.2f);
  for (int f = 0; f < 12; ++f) {
    // Before frame f the body voxel has been hit in frames 0..f-1: f occupied frames in a row.
    const VoxelHits hits = h.ever_free_map().detect(points_at({at_body}), f);
    ASSERT_EQ(hits.young.size(), 1u);
    EXPECT_EQ(hits.young[0], f >= 1 && f < 4 ? 1 : 0) << f;
    h.update(f);
  }
  // Occupancy that stopped longer than the temporal buffer ago is over, and space that was free
  // until this frame is not young (it may be ever-free instead).
  for (int f = 12; f < 15; ++f) h.update(f);
  const VoxelHits later = h.ever_free_map().detect(points_at({at_body, voxel_center(free_one, 0.2f)}), 15);
  ASSERT_EQ(later.young.size(), 2u);
  EXPECT_EQ(later.young[0], 0) << "free for 3 frames";
  EXPECT_EQ(later.young[1], 0);
  EXPECT_EQ(later.ever_free[1], 1);

  cfg.young_occupied_frames = 0;
  History none(cfg);
  none.observe_free(0, 9);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(none.ever_free_map().detect(points_at({at_body}), f).young[0], 0) << "0 makes no voxel young";
    none.update(f);
  }
}

// Voxels keep frames in 16 bits relative to their block (Block::prepare_stamps); frames a
// multiple of 65536 apart, or any number of frames without touching a block, must change no
// decision: a hit, the temporal buffer and the burn-in read the true distance in frames.
TEST(EverFreeMap, DecisionsSurviveFrameGapsOfAnyLength) {
  EverFreeConfig cfg;
  cfg.counter_to_reset = 2;
  History h(cfg);
  h.free_through_frame_9();
  ASSERT_TRUE(h.ever_free(kCenter));
  h.hit(kCenter, 10);
  h.update(10);
  EXPECT_EQ(h.at(kCenter).occ_counter, 1);
  // Each gap after the last hit: the hit is not this frame's (else it would count as a second
  // consecutive occupied frame and un-free the voxel), and the next hit restarts the count.
  int f = 10;
  for (const int gap : {65536, 65536 + 1, 3 * 65536, 100000, 65536 - 1}) {
    f += gap;
    h.update(f);
    EXPECT_TRUE(h.ever_free(kCenter)) << gap;
    h.hit(kCenter, ++f);
    h.update(f);
    EXPECT_EQ(h.at(kCenter).occ_counter, 1) << gap;
    EXPECT_TRUE(h.ever_free(kCenter)) << gap;
  }
}

// Neighbours in a block not touched for longer than 16 bits of frames are still read right:
// voxel (0, 4, 4) becomes ever-free once free for the burn-in, its neighbours in block
// (-1, 0, 0) (free since frame 0, untouched since frame 9) not vetoing.
TEST(EverFreeMap, UntouchedNeighborBlocksKeepTheirHistory) {
  History h({});
  h.observe_free(-8, 15);
  const VoxelIndex edge(0, 4, 4);
  h.set(edge, 0.1f, 1);  // occupied during frames 0-9
  for (int f = 0; f < 10; ++f) h.update(f);
  ASSERT_FALSE(h.ever_free(edge));
  h.set(edge, 0.4f, 2);
  for (const int f : {65536 + 2, 65536 + 3}) {
    h.update_block_of(edge, f);
    EXPECT_TRUE(h.ever_free(edge)) << f;
  }
}

TEST(EverFreeMap, RejectsBadConnectivity) {
  TsdfMap map;
  EverFreeConfig cfg;
  cfg.neighbor_connectivity = 8;
  EXPECT_THROW(EverFreeMap(map, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace stepaside::perception
