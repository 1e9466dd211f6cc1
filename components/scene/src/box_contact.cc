#include "hx/scene/box_contact.h"

#include <algorithm>
#include <cmath>

namespace hx::scene {

namespace {

/// closest_on_box in the box's frame (q: the point there).
BoxPoint closest_in_box_frame(const Eigen::Vector3d& q, const Eigen::Vector3d& half) {
  BoxPoint out;
  const Eigen::Vector3d clamped = q.cwiseMax(-half).cwiseMin(half);
  if (clamped != q) {
    const Eigen::Vector3d outward = q - clamped;
    out.signed_distance_m = outward.norm();
    out.normal = outward / out.signed_distance_m;
    out.point_m = clamped;
    return out;
  }
  // Inside: out through the nearest face.
  int axis = 0;
  double least = half[0] - std::abs(q[0]);
  for (int k = 1; k < 3; ++k) {
    if (half[k] - std::abs(q[k]) < least) {
      least = half[k] - std::abs(q[k]);
      axis = k;
    }
  }
  out.signed_distance_m = -least;
  out.normal[axis] = q[axis] >= 0.0 ? 1.0 : -1.0;
  out.point_m = q;
  out.point_m[axis] = out.normal[axis] * half[axis];
  return out;
}

/// The exact signed distance of q (box frame) to the box: convex in q.
double signed_distance(const Eigen::Vector3d& q, const Eigen::Vector3d& half) {
  const Eigen::Vector3d excess = q.cwiseAbs() - half;
  return excess.cwiseMax(0.0).norm() + std::min(0.0, excess.maxCoeff());
}

}  // namespace

BoxPoint closest_on_box(const Eigen::Vector3d& point_m, const Eigen::Isometry3d& world_from_box,
                        const Eigen::Vector3d& half_size_m) {
  BoxPoint p = closest_in_box_frame(world_from_box.inverse() * point_m, half_size_m);
  p.normal = world_from_box.linear() * p.normal;
  p.point_m = world_from_box * p.point_m;
  return p;
}

bool sphere_box_contact(const Eigen::Vector3d& centre_m, double radius_m, const Eigen::Isometry3d& world_from_box,
                        const Eigen::Vector3d& half_size_m, BoxContact& contact) {
  const BoxPoint p = closest_on_box(centre_m, world_from_box, half_size_m);
  if (p.signed_distance_m >= radius_m) return false;
  contact.depth_m = radius_m - p.signed_distance_m;
  contact.normal = p.normal;
  contact.point_m = p.point_m;
  contact.centre_m = centre_m;
  return true;
}

Eigen::Vector3d segment_point_deepest_in_box(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m,
                                             const Eigen::Isometry3d& world_from_box,
                                             const Eigen::Vector3d& half_size_m) {
  const Eigen::Isometry3d box_from_world = world_from_box.inverse();
  const Eigen::Vector3d a = box_from_world * a_m, d = box_from_world * b_m - a;
  const auto f = [&](double t) { return signed_distance(a + t * d, half_size_m); };
  // Golden section on [0, 1]: the bracket shrinks by 0.618 a step, to 1e-13 of the segment in 64.
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
  double f1 = f(t1), f2 = f(t2);
  for (int i = 0; i < 64; ++i) {
    if (f1 <= f2) {
      hi = t2, t2 = t1, f2 = f1;
      t1 = hi - g * (hi - lo), f1 = f(t1);
    } else {
      lo = t1, t1 = t2, f1 = f2;
      t2 = lo + g * (hi - lo), f2 = f(t2);
    }
  }
  double t = 0.5 * (lo + hi);
  // Equally deep along a stretch (a capsule lying on a face): its middle, so
  // that the force acts at the middle of the line of contact. The stretch
  // {f <= least + 1e-12 m} is an interval (f convex) around t: when neither
  // t - 1e-6 nor t + 1e-6 is in it, t is within 1e-6 of its middle and done
  // (a strict minimum, the usual case: two evaluations); else bisect for its ends.
  const double level = f(t) + 1e-12;
  constexpr double kProbe = 1e-6;
  if (f(std::max(0.0, t - kProbe)) > level && f(std::min(1.0, t + kProbe)) > level) return a_m + t * (b_m - a_m);
  const auto end_towards = [&](double outer) {
    if (f(outer) <= level) return outer;
    double inside = t;
    for (int i = 0; i < 48; ++i) {
      const double mid = 0.5 * (inside + outer);
      (f(mid) <= level ? inside : outer) = mid;
    }
    return inside;
  };
  t = 0.5 * (end_towards(0.0) + end_towards(1.0));
  return a_m + t * (b_m - a_m);
}

bool capsule_box_contact(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double radius_m,
                         const Eigen::Isometry3d& world_from_box, const Eigen::Vector3d& half_size_m,
                         BoxContact& contact) {
  return sphere_box_contact(segment_point_deepest_in_box(a_m, b_m, world_from_box, half_size_m), radius_m,
                            world_from_box, half_size_m, contact);
}

}  // namespace hx::scene
