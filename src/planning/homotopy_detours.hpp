#pragma once
// Homotopy classes for the Timed Elastic Band, restricted to the one obstacle that matters (the
// one nearest the band): a band passes it on the left or on the right, and the optimiser can
// only bend a band within its class, so escaping a local minimum takes a second band started
// on the other side (TEB's homotopy class planning; its users find exploring every obstacle's
// classes too slow, ../shared/reference/planning.md 1.3).

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <span>

namespace stepaside::planning {

/// Signed angle (rad, counter-clockwise positive) that the direction from q to a point sweeps
/// as the point runs along the polyline. Polylines with the same ends that pass q on the same
/// side sweep the same angle, passing on opposite sides differs by 2 pi (an H-signature for one
/// obstacle). A polyline right through q counts as one of the sides.
double winding_angle(std::span<const Eigen::Vector2d> polyline, const Eigen::Vector2d& q);

/// True if two polylines with these windings (same ends) pass q on different sides.
bool distinct_class(double winding_a, double winding_b);

/// The first point from + s direction (direction a unit vector), s stepping by `step` up to
/// max_offset, where clearance() reaches `target`: the way around an obstacle on that side.
/// Marching toward the obstacle crosses it and comes out beyond; nullopt if no point within
/// max_offset has room (or the arguments make no sense).
std::optional<Eigen::Vector2d> detour_point(const std::function<double(const Eigen::Vector2d&)>& clearance,
                                            const Eigen::Vector2d& from, const Eigen::Vector2d& direction,
                                            double target, double max_offset, double step);

}  // namespace stepaside::planning
