#include "sim/person_body.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace stepaside::sim {
namespace {

// Body proportions: heights as fractions of the person's height (anthropometric averages,
// rounded), radii in metres.
constexpr double kTorsoRadius = 0.17;    // half the chest width
constexpr double kTorsoBottom = 0.52;    // the torso surface spans 0.52 h .. 0.82 h
constexpr double kTorsoTop = 0.82;
constexpr double kHeadRadius = 0.11;     // the head sphere touches the top of the person
constexpr double kHipHeight = 0.52;
constexpr double kHipHalfWidth = 0.10;   // m, lateral offset of each hip from the pelvis
constexpr double kLegRadius = 0.07;
constexpr double kFootHeight = 0.07;     // m, leg axis end: the foot sphere touches the floor

// Albedos at 905 nm: clothes are darker than skin; trousers darker than shirts.
constexpr float kTorsoReflectivity = 0.35f;
constexpr float kHeadReflectivity = 0.40f;
constexpr float kLegReflectivity = 0.25f;

constexpr double kTwoPi = 2.0 * M_PI;

// Wraps an angle to [-pi, pi) (floor is much cheaper than the std::remainder of wrap_angle,
// and this runs for every beam that passes near a person).
double wrap(double a) { return a - kTwoPi * std::floor((a + M_PI) / kTwoPi); }

// A capsule: all points within `radius` of the segment a-b (a sphere when a == b).
struct Capsule {
  Capsule(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double r, float albedo)
      : a(from), b(to), length((to - from).norm()), radius(r), reflectivity(albedo) {
    axis = length > 0.0 ? Eigen::Vector3d((to - from) / length) : Eigen::Vector3d::UnitZ();
  }
  Eigen::Vector3d a, b, axis;  // axis: unit a -> b
  double length, radius;
  float reflectivity;
};

// The parts that do not move with the gait: the torso and the head.
std::array<Capsule, 2> upper_body(const PersonBody& body) {
  const double h = body.height;
  const Eigen::Vector3d pelvis(body.position.x(), body.position.y(), 0.0), up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d head = pelvis + (h - kHeadRadius) * up;
  return {Capsule(pelvis + (kTorsoBottom * h + kTorsoRadius) * up,
                  pelvis + (kTorsoTop * h - kTorsoRadius) * up, kTorsoRadius, kTorsoReflectivity),
          Capsule(head, head, kHeadRadius, kHeadReflectivity)};
}

// The legs, swinging in opposite phase: the left foot leads by stride * sin(phase).
std::array<Capsule, 2> legs(const PersonBody& body) {
  const Eigen::Vector3d forward(std::cos(body.heading), std::sin(body.heading), 0.0);
  const Eigen::Vector3d left(-forward.y(), forward.x(), 0.0);
  const Eigen::Vector3d pelvis(body.position.x(), body.position.y(), 0.0), up = Eigen::Vector3d::UnitZ();
  const double swing = body.stride * std::sin(body.gait_phase);
  auto leg = [&](double side) {
    const Eigen::Vector3d hip = pelvis + side * kHipHalfWidth * left;
    return Capsule(hip + kHipHeight * body.height * up, hip + side * swing * forward + kFootHeight * up,
                   kLegRadius, kLegReflectivity);
  };
  return {leg(+1.0), leg(-1.0)};
}

struct PartHit {
  double s;
  Eigen::Vector3d normal;
};

// Entry of a ray (from outside) into a sphere.
std::optional<PartHit> ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                  const Eigen::Vector3d& center, double radius) {
  const Eigen::Vector3d oc = o - center;
  const double b = d.dot(oc), c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double s = -b - std::sqrt(disc);
  if (s <= 0.0) return std::nullopt;
  return PartHit{s, (oc + s * d) / radius};
}

// Entry of a ray (from outside) into the side of a capsule, between its end spheres: the ray and
// its origin projected on the plane normal to the axis meet the circle of the radius.
std::optional<PartHit> ray_capsule_side(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                        const Capsule& cap) {
  if (cap.length == 0.0) return std::nullopt;
  const Eigen::Vector3d& u = cap.axis;
  const Eigen::Vector3d oa = o - cap.a;
  const Eigen::Vector3d w = oa - oa.dot(u) * u, e = d - d.dot(u) * u;
  const double a = e.squaredNorm(), b = w.dot(e), c = w.squaredNorm() - cap.radius * cap.radius;
  if (a < 1e-18) return std::nullopt;  // parallel to the axis: only the end spheres can be hit
  const double disc = b * b - a * c;
  if (disc < 0.0) return std::nullopt;
  const double s = (-b - std::sqrt(disc)) / a;
  if (s <= 0.0) return std::nullopt;
  const double along = (oa + s * d).dot(u);
  if (along < 0.0 || along > cap.length) return std::nullopt;
  return PartHit{s, (w + s * e) / cap.radius};
}

bool inside(const Eigen::Vector3d& p, const Capsule& cap) {
  const double t = std::clamp((p - cap.a).dot(cap.axis), 0.0, cap.length);
  return (p - (cap.a + t * cap.axis)).squaredNorm() <= cap.radius * cap.radius;
}

// The first surface point of a capsule: the nearest entry into its side or end spheres (the
// capsule is their union), or range 0 from inside (checked only when `may_be_inside`).
std::optional<PartHit> ray_capsule(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                   const Capsule& cap, bool may_be_inside) {
  if (may_be_inside && inside(o, cap)) return PartHit{0.0, -d};
  std::optional<PartHit> best = ray_capsule_side(o, d, cap);
  for (const Eigen::Vector3d* end : {&cap.a, &cap.b}) {
    const auto hit = ray_sphere(o, d, *end, cap.radius);
    if (hit && (!best || hit->s < best->s)) best = hit;
    if (cap.length == 0.0) break;  // a sphere: one end is enough
  }
  return best;
}

}  // namespace

double PersonBody::bounding_radius() const {
  // A leg lies within kLegRadius of the segment from the hip to the foot, whose farthest
  // point from the pelvis axis is the foot at (stride ahead, hip half-width aside).
  const double leg = std::sqrt(kHipHalfWidth * kHipHalfWidth + stride * stride) + kLegRadius;
  return std::max({kTorsoRadius, kHeadRadius, leg});
}

PersonBody interpolate(const PersonBody& a, const PersonBody& b, double s) {
  PersonBody out = a;
  out.position = a.position + s * (b.position - a.position);
  out.heading = wrap(a.heading + s * wrap(b.heading - a.heading));
  out.height = a.height + s * (b.height - a.height);
  out.gait_phase = a.gait_phase + s * wrap(b.gait_phase - a.gait_phase);
  out.stride = a.stride + s * (b.stride - a.stride);
  out.present = a.present && b.present;
  return out;
}

std::optional<RayHit> intersect(const PersonBody& body, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& dir, double max_range) {
  if (!body.present) return std::nullopt;
  // Two stacked cylinders contain the body: above the tops of the hip spheres only the torso
  // and the head (within the torso radius); below, the legs (which swing out with the stride)
  // and the bottom of the torso.
  const double split = kHipHeight * body.height + kLegRadius, radius = body.bounding_radius();
  const bool upper =
      ray_meets_cylinder(body.position, kTorsoRadius, split, body.height, origin, dir, max_range);
  const bool lower = ray_meets_cylinder(body.position, radius, 0.0, split, origin, dir, max_range);
  if (!upper && !lower) return std::nullopt;
  const bool may_be_inside = (origin.head<2>() - body.position).squaredNorm() <= radius * radius;

  std::optional<RayHit> best;
  auto test = [&](const Capsule& part) {
    const auto hit = ray_capsule(origin, dir, part, may_be_inside);
    if (!hit || hit->s > max_range || (best && hit->s >= best->range)) return;
    best = RayHit{hit->s, hit->normal, body.id, part.reflectivity};
  };
  const std::array<Capsule, 2> still = upper_body(body);
  test(still[0]);             // the torso reaches into both cylinders
  if (upper) test(still[1]);  // the head
  if (lower)
    for (const Capsule& leg : legs(body)) test(leg);
  return best;
}

}  // namespace stepaside::sim
