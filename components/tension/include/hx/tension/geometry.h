// Geometry of the 8-string 7-DOF platform (Fesharakifard et al., "Integrating
// a Grasp Exoskeleton Into a String-Based Interface for Human-Scale
// Interactions", JCISE 2008, sec. 2, seed 001_274a161f7016f15a).
//
// Frames
// ------
// World R_O (I, J, K): origin at the centre of the cubic frame, right-handed,
// z up. The eight string exits are the corners of the box |x|<=a, |y|<=b,
// |z|<=c, numbered as in the paper (sec. 2.1):
//   A1=(+a,+b,+c) A2=(-a,+b,+c) A3=(+a,-b,+c) A4=(+a,-b,-c)
//   A5=(+a,+b,-c) A6=(-a,+b,-c) A7=(-a,-b,-c) A8=(-a,-b,+c)
//
// Effector R_P (i, j, k): origin at the centre P of the circular effector,
// world_from_effector = (position_m, orientation). The four attachment
// points are the corners of a square inscribed in the circle of radius r
// (paper, Fig. 2); each carries two strings:
//   P1,2 = P + r k      (strings 1, 2 -> A1, A2: both at y=+b, z=+c)
//   P3,4 = P + r i      (strings 3, 4 -> A3, A4: both at x=+a, y=-b)
//   P5,6 = 2P - P1,2    (strings 5, 6 -> A5, A6: both at y=+b, z=-c)
//   P7,8 = 2P - P3,4    (strings 7, 8 -> A7, A8: both at x=-a, y=-b)
// where i, k are the effector's local x and z axes in world. The circle
// therefore lies in the effector's local x-z plane and its normal is the
// local y axis. This choice is forced by the paper's anchor numbering: the
// strings of P1,2 go to the top (+c) corners and those of P5,6 = 2P - P1,2
// go to the bottom (-c) corners, both on the +b side, so the diameter
// P1,2-P5,6 must be vertical (local z) for none of them to cross the hand;
// likewise strings 3,4 go to x=+a and 7,8 to x=-a, so P3,4-P7,8 is local x.
// With identity orientation and P at the centre, every string leaves its
// attachment point away from the circle and the structure is symmetric.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hx/core/config.h"

namespace hx::tension {

inline constexpr int kStringCount = 8;
using StringArray = std::array<double, kStringCount>;

/// Immutable model of the platform (frame box, tension limits, grasp range).
struct Geometry {
  double half_width_x_m = 0.0;  // a
  double half_width_y_m = 0.0;  // b
  double half_width_z_m = 0.0;  // c
  /// A1..A8 = (±a, ±b, ±c) in the paper's order (see the file comment).
  std::array<Eigen::Vector3d, kStringCount> frame_anchor{};
  double tension_min_n = 0.0;  // Tmin > 0: strings must stay taut
  double tension_max_n = 0.0;  // Tmax: motor force limit
  double grasp_radius_min_m = 0.0;
  double grasp_radius_max_m = 0.0;
};

/// Incremental length encoder of each actuating unit (paper, sec. 5: a
/// separate pulley on a 500-hole encoder). One count is a string length
/// change of pi * pulley_diameter / (counts_per_rev * edges_per_count).
struct LengthEncoder {
  int counts_per_rev = 500;
  /// 1: one count per hole (as the paper states); 4: x4 quadrature decoding.
  int edges_per_count = 1;
  double pulley_diameter_m = 0.010;
  double length_quantum_m() const;
};

/// Builds a Geometry from its parts, with the paper's anchor order.
/// Throws std::invalid_argument on a non-positive size or inconsistent limits.
Geometry make_geometry(double half_width_x_m, double half_width_y_m, double half_width_z_m,
                       double tension_min_n, double tension_max_n,
                       double grasp_radius_min_m, double grasp_radius_max_m);

/// Reads the `frame`, `tension` and `grasp_radius` sections of a platform
/// file (see config/cable/platform.yaml). Validates every value; throws
/// hx::ConfigError naming file:line:key:value.
Geometry load_geometry(const hx::ConfigNode& node);
Geometry load_geometry_file(const std::string& path);
/// Reads the optional `encoder` section (defaults above when absent).
LengthEncoder load_length_encoder(const hx::ConfigNode& node);

/// world_from_effector and the grasp radius r (distance from P to each
/// attachment point).
struct EffectorPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double grasp_radius_m = 0.0;
};

/// Index of the attachment point (0: P1,2, 1: P3,4, 2: P5,6, 3: P7,8) that
/// string i (0-based) is tied to.
inline constexpr std::array<int, kStringCount> kStringAttachment = {0, 0, 1, 1, 2, 2, 3, 3};

/// Unit vector, in the effector frame, from P to the attachment point of
/// string i (0-based): +z, +z, +x, +x, -z, -z, -x, -x.
Eigen::Vector3d attachment_direction_in_effector(int string_index);

/// Attachment point P_i in world of each string i (strings sharing a point
/// get the same value).
std::array<Eigen::Vector3d, kStringCount> attachment_points(const Geometry& geometry,
                                                            const EffectorPose& pose);
/// |A_i P_i| for every string (eq. 1).
StringArray string_lengths(const Geometry& geometry, const EffectorPose& pose);

/// True when every attachment point is strictly inside the frame box and the
/// radius is within the grasp range (a necessary condition for a usable pose).
bool pose_inside_frame(const Geometry& geometry, const EffectorPose& pose);

}  // namespace hx::tension
