#include "lio/voxel_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace stepaside::lio {
namespace {

// The splitmix64 finaliser: scrambles the packed leaf coordinates, so neighbouring leaves get
// unrelated hash slots and target times.
std::uint64_t mix(std::uint64_t key) {
  key += 0x9e3779b97f4a7c15ull;
  key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;
  key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
  return key ^ (key >> 31);
}

// A leaf's fixed fraction in [0, 1), from its mixed key.
double unit_fraction(std::uint64_t hash) { return static_cast<double>(hash >> 11) * 0x1.0p-53; }

}  // namespace

std::uint64_t leaf_key(const Eigen::Vector3d& p, double inv_leaf_size) {
  const Eigen::Array3d c = (p * inv_leaf_size).array().floor().max(-1e15).min(1e15);  // castable to int64
  const auto k = [&](int i) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(c[i]) & 0x1fffff); };
  return k(0) | (k(1) << 21) | (k(2) << 42);
}

std::vector<Eigen::Vector3d> voxel_downsample(const std::vector<Eigen::Vector3d>& points, double leaf_size) {
  std::vector<Eigen::Vector3d> out;
  if (!(leaf_size > 0.0)) {
    for (const auto& p : points)
      if (p.allFinite()) out.push_back(p);
    return out;
  }
  struct Leaf {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::vector<Leaf> leaves;
  std::unordered_map<std::uint64_t, std::size_t> index;  // packed leaf coordinates -> leaves
  index.reserve(points.size());
  const double inv = 1.0 / leaf_size;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto [it, fresh] = index.emplace(leaf_key(p, inv), leaves.size());
    if (fresh) leaves.emplace_back();
    leaves[it->second].sum += p;
    ++leaves[it->second].n;
  }
  out.reserve(leaves.size());
  for (const auto& l : leaves) out.push_back(l.sum / l.n);
  return out;
}

std::size_t LeafSelector::find(std::uint64_t key, std::uint64_t hash) const {
  const std::size_t mask = table_.size() - 1;
  std::size_t s = hash & mask;
  while (table_[s].generation == generation_ && table_[s].key != key) s = (s + 1) & mask;
  return s;
}

void LeafSelector::grow() {
  std::vector<Slot> old(table_.size() * 2, Slot{0, 0, 0});
  old.swap(table_);
  for (std::uint32_t& u : used_) {
    const Slot slot = old[u];
    u = static_cast<std::uint32_t>(find(slot.key, mix(slot.key)));
    table_[u] = slot;
  }
}

void LeafSelector::select(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                          double leaf_size, std::vector<std::size_t>& out) {
  if (points.size() != times.size()) throw std::invalid_argument("LeafSelector: one time per point");
  if (points.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("LeafSelector: more than 2^32 points in one frame");
  out.clear();
  const auto usable = [&](std::size_t i) { return points[i].allFinite() && std::isfinite(times[i]); };
  if (!(leaf_size > 0.0)) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].allFinite()) out.push_back(i);
    return;
  }
  double t_min = INFINITY, t_max = -INFINITY;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (usable(i)) {
      t_min = std::min(t_min, times[i]);
      t_max = std::max(t_max, times[i]);
    }
  const auto target = [&](std::uint64_t hash) { return t_min + unit_fraction(hash) * (t_max - t_min); };
  // A new generation marks every slot free without touching it; at the wrap the table is cleared.
  if (++generation_ == 0) {
    std::fill(table_.begin(), table_.end(), Slot{0, 0, 0});
    generation_ = 1;
  }
  used_.clear();
  const double inv = 1.0 / leaf_size;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!usable(i)) continue;
    const std::uint64_t key = leaf_key(points[i], inv);
    const std::uint64_t hash = mix(key);
    Slot& slot = table_[find(key, hash)];
    if (slot.generation != generation_) {
      slot = {key, generation_, static_cast<std::uint32_t>(i)};
      used_.push_back(static_cast<std::uint32_t>(&slot - table_.data()));
      if (2 * used_.size() > table_.size()) grow();
    } else {
      const double t = target(hash);
      if (std::abs(times[i] - t) < std::abs(times[slot.best] - t)) slot.best = static_cast<std::uint32_t>(i);
    }
  }
  out.reserve(used_.size());
  for (const std::uint32_t s : used_) out.push_back(table_[s].best);
  std::sort(out.begin(), out.end());
}

}  // namespace stepaside::lio
