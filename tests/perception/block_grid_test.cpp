#include "perception/block_grid.hpp"

#include <gtest/gtest.h>

namespace stepaside::perception {
namespace {

bool all_initial(const Block& b) {
  for (const Voxel& v : b.voxels)
    if (v.tsdf != 0.f || v.weight != 0 || v.last_update != kNoStamp || v.last_occupied != kNoStamp ||
        v.last_hit != kNoStamp || v.occ_counter != 0 || v.ever_free)
      return false;
  return true;
}

// A dropped block's array is reused for the next new block, and comes back as a fresh one:
// nothing of the old block's history may leak into space seen for the first time.
TEST(BlockGrid, ReusedBlockComesBackInItsInitialState) {
  BlockGrid grid(8, 4.0);  // keep radius 4 blocks
  Block& old = grid.get_or_allocate({0, 0, 0});
  const Voxel* array = old.voxels.data();
  for (Voxel& v : old.voxels) v = {0.1f, 7, 3, 3, 3, 9, true};
  old.touched_frame = 3;
  old.stamp_base = 100;
  old.has_ever_free_candidates = true;

  grid.drop_beyond({100.f, 0.f, 0.f}, 5.f, 1.6f);
  EXPECT_EQ(grid.block_count(), 0u);
  EXPECT_EQ(grid.spare_count(), 1u);
  EXPECT_EQ(grid.find({0, 0, 0}), nullptr);

  Block& fresh = grid.get_or_allocate({60, 0, 0});
  EXPECT_EQ(fresh.voxels.data(), array);  // the same memory, not a new allocation
  EXPECT_EQ(grid.spare_count(), 0u);
  EXPECT_EQ(grid.block_count(), 1u);
  EXPECT_EQ(fresh.index, BlockIndex(60, 0, 0));
  EXPECT_EQ(fresh.touched_frame, kNeverFrame);
  EXPECT_EQ(fresh.stamp_base, kNeverFrame);
  EXPECT_FALSE(fresh.has_ever_free_candidates);
  ASSERT_EQ(fresh.voxels.size(), 512u);
  EXPECT_TRUE(all_initial(fresh));
  EXPECT_EQ(grid.find({60, 0, 0}), &fresh);
}

// A block a whole grid away taking over a slot is reset the same way, and the free list stays
// untouched (the slot's block is reused in place).
TEST(BlockGrid, BlockAGridAwayReplacesTheSlotsBlockReset) {
  BlockGrid grid(8, 4.0);
  const int n = grid.slots_per_axis();
  Block& a = grid.get_or_allocate({1, 2, 3});
  a.voxels[5].weight = 2;
  a.voxels[5].ever_free = true;
  Block& b = grid.get_or_allocate({1 + n, 2, 3});
  EXPECT_EQ(grid.block_count(), 1u);
  EXPECT_EQ(grid.spare_count(), 0u);
  EXPECT_EQ(grid.find({1, 2, 3}), nullptr);
  EXPECT_EQ(b.index, BlockIndex(1 + n, 2, 3));
  EXPECT_TRUE(all_initial(b));
}

// A block's 16-bit stamps survive any gap between the frames that write them: stamps of the
// last kStampHorizon frames keep their frame through a rebase, older ones stay older than the
// burn-in and the temporal buffer (and not "never"), unwritten ones stay "never".
TEST(BlockGrid, FrameStampsSurviveRebasing) {
  Block b;
  b.voxels.resize(3);
  b.prepare_stamps(7);
  b.voxels[0].last_hit = b.stamp(7);
  b.voxels[1].last_occupied = b.stamp(7);
  EXPECT_EQ(b.frame_of(b.voxels[0].last_hit), 7);
  for (std::int32_t frame = 8; frame < 2'000'000; frame += 9'999) {
    b.prepare_stamps(frame);
    b.voxels[1].last_occupied = b.stamp(frame);  // rewritten every time
    EXPECT_EQ(b.frame_of(b.voxels[1].last_occupied), frame);
    const std::int32_t old = b.frame_of(b.voxels[0].last_hit);
    if (frame - 7 < kStampHorizon) {
      EXPECT_EQ(old, 7);
    } else {
      EXPECT_NE(old, kNeverFrame);
      EXPECT_LE(old, frame - kStampHorizon + 1);
    }
    EXPECT_EQ(b.frame_of(b.voxels[2].last_update), kNeverFrame);
    EXPECT_GE(static_cast<std::int64_t>(frame) - b.stamp_base, kStampHorizon);
  }
}

// Memory is that of the most blocks held at once: blocks dropped while driving are reused.
TEST(BlockGrid, DrivingReusesDroppedBlocks) {
  BlockGrid grid(8, 4.0);
  std::size_t most_held = 0;
  for (int step = 0; step < 50; ++step) {
    const Eigen::Vector3f centre(1.6f * static_cast<float>(step), 0.f, 0.f);
    grid.drop_beyond(centre, 4.f * 1.6f, 1.6f);
    for (int x = -2; x <= 2; ++x) grid.get_or_allocate({step + x, 0, 0});
    most_held = std::max(most_held, grid.block_count());
  }
  EXPECT_LE(grid.block_count() + grid.spare_count(), most_held + 1);
}

}  // namespace
}  // namespace stepaside::perception
