#pragma once
// The linear programs of ORCA (van den Berg, Guy, Lin, Manocha 2011, section 5.2-5.3), in
// velocity space:
//
//   v_new = argmin_{v in D(0, max_speed) ∩ ORCA} |v - v_pref|                    (the 2D program)
//
// where ORCA is the intersection of half-planes, solved with the incremental algorithm: the
// constraints are added one by one; while the current optimum satisfies a new one it stays,
// otherwise the new optimum lies on that constraint's boundary line, a 1D program over the
// segment of the line inside the disc and the earlier half-planes. In a random order this is
// expected linear time (Seidel's algorithm, as the paper uses).
//
// When the half-planes have no common point inside the disc (a dense crowd), the paper picks
// the velocity that violates them least:
//
//   v_new = argmin_{v in D(0, max_speed) ∩ H} max_i d_i(v)                       (the 3D program)
//
// with d_i(v) the signed distance by which v lies outside half-plane i and H the half-planes
// that must hold (static obstacles, the robot's own limits). Solved incrementally in (v, d):
// when half-plane i is violated by more than the current d, the optimum lies where d = d_i(v),
// and every earlier soft half-plane j becomes d_j(v) <= d_i(v), a half-plane of v (the
// bisector of lines i and j); maximising how far v goes into i over those is again a 2D program.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "planning/half_plane.hpp"

namespace stepaside::planning {

/// The 2D program over `half_planes` in their given order. With `direction` false the result is
/// the admissible point nearest `target`; with it true, the admissible point farthest along the
/// unit vector `target`. Returns the index of the first half-plane that cannot be met (`result`
/// then holds the optimum of the ones before it), or nullopt when all are met.
std::optional<std::size_t> solve_linear_program_2d(std::span<const HalfPlane> half_planes, double max_speed,
                                                   const Eigen::Vector2d& target, bool direction,
                                                   Eigen::Vector2d& result);

/// The 3D program, started from the 2D one that failed at `first_failed` with `result` (the
/// optimum of the half-planes before it). The first `hard_count` half-planes always hold;
/// `hard_count <= first_failed` is required (the hard ones are feasible among themselves).
/// Returns the least-violating velocity; its largest violation is max_violation().
Eigen::Vector2d solve_linear_program_3d(std::span<const HalfPlane> half_planes, std::size_t hard_count,
                                        std::size_t first_failed, double max_speed, Eigen::Vector2d result);

/// Largest violation of v over half_planes (0 when v meets them all, or there are none).
double max_violation(std::span<const HalfPlane> half_planes, const Eigen::Vector2d& v);

}  // namespace stepaside::planning
