#pragma once
// Voxel neighbourhoods: the 6 face, 18 face+edge or 26 face+edge+corner neighbours.

#include <stdexcept>
#include <vector>

#include "perception/voxel.hpp"

namespace stepaside::perception {

/// Offsets of the neighbours of a voxel for `connectivity` 6, 18 or 26 (throws otherwise).
inline std::vector<VoxelIndex> neighbor_offsets(int connectivity) {
  if (connectivity != 6 && connectivity != 18 && connectivity != 26)
    throw std::invalid_argument("neighbour connectivity must be 6, 18 or 26");
  const int max_nonzero = connectivity == 6 ? 1 : connectivity == 18 ? 2 : 3;
  std::vector<VoxelIndex> offsets;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero >= 1 && nonzero <= max_nonzero) offsets.emplace_back(x, y, z);
      }
  return offsets;
}

}  // namespace stepaside::perception
