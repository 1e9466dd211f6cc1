#include "hx/demo_env/demo_environment.h"

#include "hx/scene/box_contact.h"

#include <algorithm>
#include <cmath>

namespace hx::demo_env {

namespace {

Eigen::Vector3d vector3_or(const hx::ConfigNode& node, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!node.has(key)) return fallback;
  const std::vector<double> v = node.get_vector(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d limit_norm(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}

}  // namespace

DemoEnvironmentModel load_demo_environment(const hx::ConfigNode& node) {
  node.expect_only_keys({"frame_centre_m", "frame_half_width_m", "wall_stiffness_n_per_m", "wall_damping_n_s_per_m",
                         "force_limit_n", "cylinder_centre_m", "cylinder_radius_m", "cylinder_half_height_m",
                         "cylinder_mass_kg", "enclose_tolerance_m", "latch_tolerance_m", "release_hysteresis_m",
                         "grasp_rendering", "grasp_stiffness_n_per_m", "grasp_damping_n_s_per_m",
                         "grasp_integral_n_per_m_s", "grasp_remote_integral_n_per_m_s", "grasp_force_limit_n",
                         "gravity_mps2", "object_stiffness_n_per_m", "object_damping_n_s_per_m", "object_friction",
                         "object_friction_stiffness_n_per_m", "object_friction_damping_n_s_per_m",
                         "held_stiffness_n_per_m", "held_damping_n_s_per_m", "held_angular_stiffness_nm_per_rad",
                         "held_angular_damping_nm_s_per_rad"});
  DemoEnvironmentModel m;
  m.frame_centre_m = vector3_or(node, "frame_centre_m", m.frame_centre_m);
  m.frame_half_width_m = vector3_or(node, "frame_half_width_m", m.frame_half_width_m);
  if ((m.frame_half_width_m.array() <= 0.0).any()) node.child("frame_half_width_m").fail("must be positive");
  m.wall_stiffness_n_per_m = node.get_in_range_or<double>("wall_stiffness_n_per_m", 0.0, 1e6, m.wall_stiffness_n_per_m);
  m.wall_damping_n_s_per_m = node.get_in_range_or<double>("wall_damping_n_s_per_m", 0.0, 1e4, m.wall_damping_n_s_per_m);
  m.force_limit_n = node.get_in_range_or<double>("force_limit_n", 0.0, 1e4, m.force_limit_n);
  m.cylinder_centre_m = vector3_or(node, "cylinder_centre_m", m.cylinder_centre_m);
  m.cylinder_radius_m = node.get_in_range_or<double>("cylinder_radius_m", 1e-3, 1.0, m.cylinder_radius_m);
  m.cylinder_half_height_m = node.get_in_range_or<double>("cylinder_half_height_m", 1e-3, 1.0, m.cylinder_half_height_m);
  m.cylinder_mass_kg = node.get_in_range_or<double>("cylinder_mass_kg", 0.0, 100.0, m.cylinder_mass_kg);
  m.enclose_tolerance_m = node.get_in_range_or<double>("enclose_tolerance_m", 0.0, 0.1, m.enclose_tolerance_m);
  m.latch_tolerance_m = node.get_in_range_or<double>("latch_tolerance_m", 0.0, 0.1, m.latch_tolerance_m);
  m.release_hysteresis_m = node.get_in_range_or<double>("release_hysteresis_m", 0.0, 0.1, m.release_hysteresis_m);
  if (m.release_hysteresis_m < m.latch_tolerance_m) {
    node.fail("release_hysteresis_m (" + std::to_string(m.release_hysteresis_m) + ") must be >= latch_tolerance_m (" +
              std::to_string(m.latch_tolerance_m) + ")");
  }
  const std::string rendering = node.get_or<std::string>("grasp_rendering", "local");
  if (rendering != "local" && rendering != "remote") {
    node.child("grasp_rendering").fail("expected local or remote, got '" + rendering + "'");
  }
  m.grasp_local = rendering == "local";
  m.grasp_integral_n_per_m_s =
      node.get_in_range_or<double>("grasp_integral_n_per_m_s", 0.0, 1e8, m.grasp_integral_n_per_m_s);
  m.grasp_remote_integral_n_per_m_s =
      node.get_in_range_or<double>("grasp_remote_integral_n_per_m_s", 0.0, 1e8, m.grasp_remote_integral_n_per_m_s);
  m.grasp_stiffness_n_per_m = node.get_in_range_or<double>("grasp_stiffness_n_per_m", 0.0, 1e6, m.grasp_stiffness_n_per_m);
  m.grasp_damping_n_s_per_m = node.get_in_range_or<double>("grasp_damping_n_s_per_m", 0.0, 1e4, m.grasp_damping_n_s_per_m);
  m.grasp_force_limit_n = node.get_in_range_or<double>("grasp_force_limit_n", 0.0, 1e4, m.grasp_force_limit_n);
  m.gravity_mps2 = node.get_in_range_or<double>("gravity_mps2", 0.0, 100.0, m.gravity_mps2);
  m.object_stiffness_n_per_m =
      node.get_in_range_or<double>("object_stiffness_n_per_m", 0.0, 1e6, m.object_stiffness_n_per_m);
  m.object_damping_n_s_per_m =
      node.get_in_range_or<double>("object_damping_n_s_per_m", 0.0, 1e4, m.object_damping_n_s_per_m);
  m.object_friction = node.get_in_range_or<double>("object_friction", 0.0, 5.0, m.object_friction);
  m.object_friction_stiffness_n_per_m = node.get_in_range_or<double>(
      "object_friction_stiffness_n_per_m", 0.0, 1e6, m.object_friction_stiffness_n_per_m);
  m.object_friction_damping_n_s_per_m = node.get_in_range_or<double>(
      "object_friction_damping_n_s_per_m", 0.0, 1e4, m.object_friction_damping_n_s_per_m);
  m.held_stiffness_n_per_m = node.get_in_range_or<double>("held_stiffness_n_per_m", 0.0, 1e6, m.held_stiffness_n_per_m);
  m.held_damping_n_s_per_m = node.get_in_range_or<double>("held_damping_n_s_per_m", 0.0, 1e4, m.held_damping_n_s_per_m);
  m.held_angular_stiffness_nm_per_rad = node.get_in_range_or<double>(
      "held_angular_stiffness_nm_per_rad", 0.0, 1e4, m.held_angular_stiffness_nm_per_rad);
  m.held_angular_damping_nm_s_per_rad = node.get_in_range_or<double>(
      "held_angular_damping_nm_s_per_rad", 0.0, 1e3, m.held_angular_damping_nm_s_per_rad);
  return m;
}

DemoEnvironmentData make_demo_environment_data(const DemoEnvironmentModel& model) {
  DemoEnvironmentData data;
  data.world_from_object.translation() = model.cylinder_centre_m;
  return data;
}

WrenchRequest compute_wrench(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector) {
  WrenchRequest request;
  const Eigen::Vector3d& p = effector.position_m;
  const double r = effector.grasp_radius_m;

  // God object: move from the previous proxy towards p, inside the box shrunk
  // by the sphere radius (convex: the result is the projection of p).
  const Eigen::Vector3d half = (model.frame_half_width_m.array() - r).max(0.0).matrix();
  const Eigen::Vector3d lo = model.frame_centre_m - half, hi = model.frame_centre_m + half;
  data.proxy_m = p.cwiseMax(lo).cwiseMin(hi);
  data.proxy_valid = true;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double penetration = data.proxy_m[k] - p[k];  // > 0: pushed back along +k
    if (penetration == 0.0) continue;
    request.wall_contact = true;
    const double normal = penetration > 0.0 ? 1.0 : -1.0;
    const double approach_speed = -effector.velocity_mps[k] * normal;  // > 0 going further in
    force[k] = model.wall_stiffness_n_per_m * penetration + normal * model.wall_damping_n_s_per_m * approach_speed;
    if (force[k] * normal < 0.0) force[k] = 0.0;  // a wall only pushes
  }
  force = limit_norm(force, model.force_limit_n);

  // Grasp latch with hysteresis.
  const double R = model.cylinder_radius_m;
  const Eigen::Vector3d axis_point = data.world_from_object.translation();
  const Eigen::Vector2d offset(p.x() - axis_point.x(), p.y() - axis_point.y());
  const bool encloses = offset.norm() + R <= r + model.enclose_tolerance_m &&
                        std::abs(p.z() - axis_point.z()) <= model.cylinder_half_height_m;
  const Eigen::Isometry3d world_from_effector = Eigen::Translation3d(p) * effector.orientation;
  if (!data.grasped && encloses && r <= R + model.latch_tolerance_m) {
    data.grasped = true;
    data.effector_from_object = world_from_effector.inverse() * data.world_from_object;
  } else if (data.grasped && r > R + model.release_hysteresis_m) {
    data.grasped = false;
    data.grasp_integral_m_s = 0.0;
  }
  if (data.grasped) {
    data.world_from_object = world_from_effector * data.effector_from_object;
    if (model.grasp_local) {
      request.grasp_stop = {true, R, model.grasp_stiffness_n_per_m, model.grasp_damping_n_s_per_m,
                            model.grasp_integral_n_per_m_s, model.grasp_force_limit_n};
    } else {
      // Remote: the grasp force for this estimate, rendered by the solver.
      const double ki = model.grasp_remote_integral_n_per_m_s;
      const double dt = data.previous_stamp_ns > 0 && effector.stamp_ns > data.previous_stamp_ns
                            ? std::min(0.01, (effector.stamp_ns - data.previous_stamp_ns) * 1e-9)
                            : 0.0;
      data.grasp_integral_m_s =
          ki > 0.0 ? std::clamp(data.grasp_integral_m_s + (R - r) * dt, 0.0, model.grasp_force_limit_n / ki) : 0.0;
      const double g = model.grasp_stiffness_n_per_m * std::max(0.0, R - r) + ki * data.grasp_integral_m_s -
                       model.grasp_damping_n_s_per_m * effector.grasp_rate_mps;
      request.grasp_force_n = r < R || data.grasp_integral_m_s > 0.0 ? std::clamp(g, 0.0, model.grasp_force_limit_n) : 0.0;
    }
    force.z() -= model.cylinder_mass_kg * model.gravity_mps2;
    // The weight acts at the object's centre: a moment about the effector centre.
    const Eigen::Vector3d lever = data.world_from_object.translation() - p;
    request.moment_nm = lever.cross(Eigen::Vector3d(0.0, 0.0, -model.cylinder_mass_kg * model.gravity_mps2));
  }
  request.force_n = force;
  request.grasped = data.grasped;
  data.previous_stamp_ns = effector.stamp_ns;
  return request;
}

bool sphere_box_contact(const Eigen::Vector3d& centre_m, double radius_m, const MovableBox& box, double& depth_m,
                        Eigen::Vector3d& normal, Eigen::Vector3d& point_m) {
  hx::scene::BoxContact contact;
  if (!hx::scene::sphere_box_contact(centre_m, radius_m, box.world_from_box, 0.5 * box.size_m, contact)) return false;
  depth_m = contact.depth_m;
  normal = contact.normal;
  point_m = contact.point_m;
  return true;
}

namespace {

/// Stick-slip friction on the hand touching `box` (normal `n`, normal force
/// `normal_n`, hand-minus-surface velocity at the contact `relative`): the
/// bristle's spring, stretched by the tangential sliding since the last
/// estimate, plus the damper; past mu N it slips, the stretch held there.
Eigen::Vector3d friction(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector,
                         const MovableBox& box, const Eigen::Vector3d& n, const Eigen::Vector3d& relative,
                         double normal_n) {
  const std::size_t i = box.object_index;
  const auto tangential = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(n) * n; };
  const Eigen::Vector3d sliding = tangential(relative);
  if (!data.stuck[i]) {
    data.stuck[i] = true;
    data.stretch_m[i].setZero();
  } else if (effector.stamp_ns > data.stretch_stamp_ns[i]) {
    const double dt = std::min(0.01, 1e-9 * static_cast<double>(effector.stamp_ns - data.stretch_stamp_ns[i]));
    data.stretch_m[i] = tangential(data.stretch_m[i] + sliding * dt);
  }
  data.stretch_stamp_ns[i] = effector.stamp_ns;
  const double k = model.object_friction_stiffness_n_per_m, cap = model.object_friction * normal_n;
  if (k * data.stretch_m[i].norm() > cap) data.stretch_m[i] *= cap / (k * data.stretch_m[i].norm());  // slipping
  Eigen::Vector3d f = -k * data.stretch_m[i] - model.object_friction_damping_n_s_per_m * sliding;
  if (f.norm() > cap) f *= cap / f.norm();
  return f;
}

/// The held object's coupling (docs/scene.md, "Grasp"): its force and couple
/// into `contacts` (three entries), the hand's share -F added to `on_hand`.
/// The object's place in the hand is frozen when the grasp begins. The
/// moment of -F about the hand (its lever is the object's offset from the
/// effector, 12 cm in the grasp and lift) and -tau are not rendered: with
/// them the hand's rotation and the coupling fed each other through the
/// loop's delay (the felt force swung +-12 N around the weight).
void couple_held(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector,
                 const MovableBox& box, ObjectContacts& contacts, Eigen::Vector3d& on_hand) {
  const Eigen::Isometry3d world_from_effector = Eigen::Translation3d(effector.position_m) * effector.orientation;
  if (data.held_object != static_cast<int>(box.object_index)) {
    data.held_object = static_cast<int>(box.object_index);
    data.effector_from_held = world_from_effector.inverse() * box.world_from_box;
  }
  const Eigen::Isometry3d target = world_from_effector * data.effector_from_held;
  const Eigen::Vector3d centre = box.world_from_box.translation();
  const Eigen::Vector3d lever = target.translation() - effector.position_m;
  const Eigen::Vector3d target_velocity = effector.velocity_mps + effector.angular_velocity_radps.cross(lever);
  const Eigen::Vector3d force = model.held_stiffness_n_per_m * (target.translation() - centre) +
                                model.held_damping_n_s_per_m * (target_velocity - box.linear_velocity_mps);
  const Eigen::AngleAxisd rotation(target.linear() * box.world_from_box.linear().transpose());
  const Eigen::Vector3d torque =
      model.held_angular_stiffness_nm_per_rad * rotation.angle() * rotation.axis() +
      model.held_angular_damping_nm_s_per_rad * (effector.angular_velocity_radps - box.angular_velocity_radps);
  contacts.contacts[contacts.count++] = {box.object_index, force, centre};
  // The torque as a couple: +f at c + r and -f at c - r give 2 r x f = torque
  // for any r perpendicular to it, f = (torque x r) / (2 |r|^2).
  Eigen::Vector3d r = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
  if (torque.norm() > 1e-12) {
    const Eigen::Vector3d any =
        std::abs(torque.x()) < 0.9 * torque.norm() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    r = 0.05 * torque.cross(any).normalized();
    f = torque.cross(r) / (2.0 * r.squaredNorm());
  }
  contacts.contacts[contacts.count++] = {box.object_index, f, centre + r};
  contacts.contacts[contacts.count++] = {box.object_index, -f, centre - r};
  on_hand -= force;
}

}  // namespace

WrenchRequest compute_wrench(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector,
                             const MovableBox* boxes, std::size_t box_count, ObjectContacts& contacts, int held_object) {
  std::array<bool, 128> touching{};
  WrenchRequest request = compute_wrench(model, data, effector);
  contacts.count = 0;
  Eigen::Vector3d on_hand = Eigen::Vector3d::Zero();
  const MovableBox* held = nullptr;
  for (std::size_t i = 0; i < box_count; ++i)
    if (held_object >= 0 && boxes[i].object_index == static_cast<uint32_t>(held_object)) held = &boxes[i];
  if (held == nullptr) data.held_object = -1;  // let go (or gone): a new grasp takes the object where it is then
  // The held object's three entries are kept free.
  const std::size_t pushes = held != nullptr ? kMaxObjectContacts - 3 : kMaxObjectContacts;
  for (std::size_t i = 0; i < box_count && contacts.count < pushes; ++i) {
    const MovableBox& box = boxes[i];
    if (box.cylinder || &box == held) continue;  // passed over (the seed's cylinder), or held
    hx::scene::BoxContact contact;  // the geometry and the coupling shared with the scene service
    if (!hx::scene::sphere_box_contact(effector.position_m, effector.grasp_radius_m, box.world_from_box,
                                       0.5 * box.size_m, contact))
      continue;
    if (box.object_index < touching.size()) touching[box.object_index] = true;
    const Eigen::Vector3d& n = contact.normal;
    const Eigen::Vector3d& point = contact.point_m;
    const Eigen::Vector3d relative =
        effector.velocity_mps - hx::scene::box_velocity_at(box.linear_velocity_mps, box.angular_velocity_radps,
                                                           box.world_from_box.translation(), point);
    const double magnitude = hx::scene::coupling_normal_force_n(
        contact, {model.object_stiffness_n_per_m, model.object_damping_n_s_per_m}, relative);
    Eigen::Vector3d f = magnitude * n;  // on the hand
    if (model.object_friction > 0.0 && box.object_index < data.stuck.size()) f += friction(model, data, effector, box, n, relative, magnitude);
    on_hand += f;
    contacts.contacts[contacts.count++] = {box.object_index, -f, point};
  }
  for (std::size_t i = 0; i < touching.size(); ++i)
    if (!touching[i]) data.stuck[i] = false;  // let go: it sticks anew where it next touches
  if (held != nullptr) couple_held(model, data, effector, *held, contacts, on_hand);
  if (contacts.count == 0) return request;
  // One limit for the sum: every contact scaled alike, so each object gets
  // the exact opposite of the hand's share.
  const Eigen::Vector3d total = request.force_n + on_hand;
  const double norm = total.norm();
  const double scale = norm > model.force_limit_n ? model.force_limit_n / norm : 1.0;
  request.force_n = scale * total;
  for (std::size_t c = 0; c < contacts.count; ++c) contacts.contacts[c].force_n *= scale;
  return request;
}

}  // namespace hx::demo_env
