#pragma once
// A small open-addressing hash map from packed voxel keys to int32 values, rebuilt every frame
// (for the voxels that points fell in): linear probing in one flat array, cleared in O(size).

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/random.hpp"

namespace stepaside::perception {

class VoxelKeyMap {
 public:
  /// Empties the map, sized for about `expected` keys.
  void reset(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    if (cap != keys_.size()) {
      keys_.assign(cap, kEmpty);
      values_.resize(cap);
    } else {
      std::fill(keys_.begin(), keys_.end(), kEmpty);
    }
    size_ = 0;
  }

  /// The value of `key`, inserting `value` first if the key is new; second = inserted.
  std::pair<std::int32_t, bool> try_emplace(std::uint64_t key, std::int32_t value) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t i = home(key);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return {values_[i], false};
      i = (i + 1) & (keys_.size() - 1);
    }
    keys_[i] = key;
    values_[i] = value;
    ++size_;
    return {value, true};
  }

  /// The value of `key`, or -1.
  std::int32_t find(std::uint64_t key) const {
    if (keys_.empty()) return -1;
    std::size_t i = home(key);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return values_[i];
      i = (i + 1) & (keys_.size() - 1);
    }
    return -1;
  }

  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = ~0ULL;  // pack_key never sets the top bit

  std::size_t home(std::uint64_t key) const { return mix64(key) & (keys_.size() - 1); }

  void grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<std::int32_t> values = std::move(values_);
    keys_.assign(keys.empty() ? 16 : 2 * keys.size(), kEmpty);
    values_.resize(keys_.size());
    size_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty) try_emplace(keys[i], values[i]);
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> values_;
  std::size_t size_ = 0;
};

}  // namespace stepaside::perception
