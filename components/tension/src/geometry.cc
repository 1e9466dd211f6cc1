#include "hx/tension/geometry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hx::tension {

double LengthEncoder::length_quantum_m() const {
  return M_PI * pulley_diameter_m / (static_cast<double>(counts_per_rev) * edges_per_count);
}

Geometry make_geometry(double half_width_x_m, double half_width_y_m, double half_width_z_m,
                       double tension_min_n, double tension_max_n,
                       double grasp_radius_min_m, double grasp_radius_max_m) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("hx::tension::make_geometry: ") + what);
  };
  require(std::isfinite(half_width_x_m) && half_width_x_m > 0.0, "half_width_x_m must be > 0");
  require(std::isfinite(half_width_y_m) && half_width_y_m > 0.0, "half_width_y_m must be > 0");
  require(std::isfinite(half_width_z_m) && half_width_z_m > 0.0, "half_width_z_m must be > 0");
  require(std::isfinite(tension_min_n) && tension_min_n > 0.0, "tension_min_n must be > 0");
  require(std::isfinite(tension_max_n) && tension_max_n > tension_min_n,
          "tension_max_n must be > tension_min_n");
  require(std::isfinite(grasp_radius_min_m) && grasp_radius_min_m > 0.0,
          "grasp_radius_min_m must be > 0");
  require(std::isfinite(grasp_radius_max_m) && grasp_radius_max_m > grasp_radius_min_m,
          "grasp_radius_max_m must be > grasp_radius_min_m");
  const double smallest = std::min({half_width_x_m, half_width_y_m, half_width_z_m});
  require(grasp_radius_max_m < smallest, "grasp_radius_max_m must fit inside the frame");

  Geometry g;
  g.half_width_x_m = half_width_x_m;
  g.half_width_y_m = half_width_y_m;
  g.half_width_z_m = half_width_z_m;
  const double a = half_width_x_m, b = half_width_y_m, c = half_width_z_m;
  // Paper, sec. 2.1.
  g.frame_anchor = {Eigen::Vector3d(+a, +b, +c), Eigen::Vector3d(-a, +b, +c),
                    Eigen::Vector3d(+a, -b, +c), Eigen::Vector3d(+a, -b, -c),
                    Eigen::Vector3d(+a, +b, -c), Eigen::Vector3d(-a, +b, -c),
                    Eigen::Vector3d(-a, -b, -c), Eigen::Vector3d(-a, -b, +c)};
  g.tension_min_n = tension_min_n;
  g.tension_max_n = tension_max_n;
  g.grasp_radius_min_m = grasp_radius_min_m;
  g.grasp_radius_max_m = grasp_radius_max_m;
  return g;
}

Geometry load_geometry(const hx::ConfigNode& node) {
  const hx::ConfigNode frame = node.child("frame");
  frame.expect_only_keys({"half_width_x_m", "half_width_y_m", "half_width_z_m"});
  const hx::ConfigNode tension = node.child("tension");
  tension.expect_only_keys({"min_n", "max_n"});
  const hx::ConfigNode grasp = node.child("grasp_radius");
  grasp.expect_only_keys({"min_m", "max_m"});

  const double a = frame.get_in_range<double>("half_width_x_m", 0.05, 10.0);
  const double b = frame.get_in_range<double>("half_width_y_m", 0.05, 10.0);
  const double c = frame.get_in_range<double>("half_width_z_m", 0.05, 10.0);
  const double t_min = tension.get_in_range<double>("min_n", 1e-3, 1e4);
  const double t_max = tension.get_in_range<double>("max_n", 1e-3, 1e4);
  if (t_max <= t_min) {
    std::ostringstream msg;
    msg << "max_n: must exceed min_n (" << t_min << "), got " << t_max;
    tension.child("max_n").fail(msg.str());
  }
  const double r_min = grasp.get_in_range<double>("min_m", 1e-3, 1.0);
  const double r_max = grasp.get_in_range<double>("max_m", 1e-3, 1.0);
  if (r_max <= r_min) {
    std::ostringstream msg;
    msg << "must exceed min_m (" << r_min << "), got " << r_max;
    grasp.child("max_m").fail(msg.str());
  }
  if (r_max >= std::min({a, b, c})) {
    std::ostringstream msg;
    msg << "must be smaller than the smallest frame half width (" << std::min({a, b, c})
        << "), got " << r_max;
    grasp.child("max_m").fail(msg.str());
  }
  return make_geometry(a, b, c, t_min, t_max, r_min, r_max);
}

Geometry load_geometry_file(const std::string& path) {
  return load_geometry(hx::load_config(path));
}

LengthEncoder load_length_encoder(const hx::ConfigNode& node) {
  LengthEncoder encoder;
  const auto section = node.optional_child("encoder");
  if (!section) return encoder;
  section->expect_only_keys({"counts_per_rev", "edges_per_count", "pulley_diameter_m"});
  encoder.counts_per_rev = section->get_in_range<int>("counts_per_rev", 1, 1 << 24);
  encoder.edges_per_count = section->get_in_range_or<int>("edges_per_count", 1, 4, 1);
  if (encoder.edges_per_count != 1 && encoder.edges_per_count != 2 &&
      encoder.edges_per_count != 4) {
    section->child("edges_per_count").fail("must be 1, 2 or 4, got " +
                                           std::to_string(encoder.edges_per_count));
  }
  encoder.pulley_diameter_m = section->get_in_range<double>("pulley_diameter_m", 1e-4, 1.0);
  return encoder;
}

Eigen::Vector3d attachment_direction_in_effector(int string_index) {
  switch (kStringAttachment[static_cast<std::size_t>(string_index)]) {
    case 0: return Eigen::Vector3d::UnitZ();
    case 1: return Eigen::Vector3d::UnitX();
    case 2: return -Eigen::Vector3d::UnitZ();
    default: return -Eigen::Vector3d::UnitX();
  }
}

std::array<Eigen::Vector3d, kStringCount> attachment_points(const Geometry& geometry,
                                                            const EffectorPose& pose) {
  (void)geometry;
  const Eigen::Matrix3d world_from_effector = pose.orientation.normalized().toRotationMatrix();
  const Eigen::Vector3d up = pose.grasp_radius_m * world_from_effector.col(2);     // P1,2 - P
  const Eigen::Vector3d side = pose.grasp_radius_m * world_from_effector.col(0);   // P3,4 - P
  const Eigen::Vector3d& p = pose.position_m;
  return {p + up, p + up, p + side, p + side, p - up, p - up, p - side, p - side};
}

StringArray string_lengths(const Geometry& geometry, const EffectorPose& pose) {
  const auto points = attachment_points(geometry, pose);
  StringArray lengths{};
  for (int i = 0; i < kStringCount; ++i) {
    lengths[static_cast<std::size_t>(i)] =
        (geometry.frame_anchor[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(i)]).norm();
  }
  return lengths;
}

bool pose_inside_frame(const Geometry& geometry, const EffectorPose& pose) {
  if (!(pose.grasp_radius_m >= geometry.grasp_radius_min_m &&
        pose.grasp_radius_m <= geometry.grasp_radius_max_m)) {
    return false;
  }
  const auto points = attachment_points(geometry, pose);
  for (const auto& p : points) {
    if (!(std::abs(p.x()) < geometry.half_width_x_m && std::abs(p.y()) < geometry.half_width_y_m &&
          std::abs(p.z()) < geometry.half_width_z_m)) {
      return false;
    }
  }
  return true;
}

}  // namespace hx::tension
