#include "hx/world/world_dynamics.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace hx::world {

namespace {

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform to_bt(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                     to_bt(Eigen::Vector3d(pose.translation())));
}

// A box's collision margin: Bullet's default 4 cm rounds a 10 cm box badly.
btScalar box_margin(const Eigen::Vector3d& size_m) { return btScalar(std::min(0.002, 0.1 * size_m.minCoeff())); }

// Bullet multiplies the two bodies' coefficients: sqrt(mu) each gives the geometric mean.
btScalar combined_friction_share(double mu) { return btScalar(std::sqrt(mu)); }

}  // namespace

// Release order: bodies and collision objects leave the world before the
// world goes, shapes and meshes after their objects (members are destroyed
// in reverse order of declaration; the destructor removes the objects first).
struct WorldDynamics::Bullet {
  WorldOptions options;
  std::vector<scene::MovableObject> objects;
  int64_t steps = 0;

  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  // The static scene's triangles, copied: Bullet's mesh interface points into them.
  struct StaticMesh {
    std::vector<Eigen::Vector3f> vertices;
    std::vector<Eigen::Vector3i> triangles;
    std::unique_ptr<btTriangleIndexVertexArray> arrays;
  };
  std::vector<std::unique_ptr<StaticMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  ~Bullet() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
  }

  void add_static(const scene::Collider& c, const scene::Material& material) {
    btTransform placement = btTransform::getIdentity();
    if (c.is_box()) {
      auto box = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * c.box_size_m)));
      box->setMargin(box_margin(c.box_size_m));
      shapes.push_back(std::move(box));
      placement = to_bt(c.world_from_box);
    } else {
      auto mesh = std::make_unique<StaticMesh>();
      mesh->vertices = c.world_vertices;
      mesh->triangles = c.triangles;
      static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(btScalar), "Bullet is built in single precision");
      mesh->arrays = std::make_unique<btTriangleIndexVertexArray>(
          static_cast<int>(mesh->triangles.size()), mesh->triangles.data()->data(), int(sizeof(Eigen::Vector3i)),
          static_cast<int>(mesh->vertices.size()), mesh->vertices.data()->data(), int(sizeof(Eigen::Vector3f)));
      shapes.push_back(std::make_unique<btBvhTriangleMeshShape>(mesh->arrays.get(), true));
      meshes.push_back(std::move(mesh));
    }
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shapes.back().get());
    object->setWorldTransform(placement);
    object->setFriction(combined_friction_share(material.friction));
    object->setRestitution(1.0);
    world.addCollisionObject(object.get());
    statics.push_back(std::move(object));
  }

  void add_body(const scene::MovableObject& m) {
    // A cylinder's axis is its z (btCylinderShapeZ takes the bounding box's half extents).
    std::unique_ptr<btConvexInternalShape> shape;
    if (m.shape == scene::MovableShape::cylinder)
      shape = std::make_unique<btCylinderShapeZ>(to_bt(Eigen::Vector3d(0.5 * m.box_size_m)));
    else
      shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * m.box_size_m)));
    shape->setMargin(box_margin(m.box_size_m));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(m.mass_kg), nullptr, shape.get(), to_bt(m.inertia_kg_m2));
    info.m_startWorldTransform = to_bt(m.world_from_object);
    info.m_friction = combined_friction_share(m.friction);
    info.m_restitution = btScalar(m.restitution);
    info.m_linearDamping = 0;
    info.m_angularDamping = 0;
    shapes.push_back(std::move(shape));
    auto body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(body.get());
    bodies.push_back(std::move(body));
  }
};

WorldDynamics::WorldDynamics(const scene::SceneModel& scene, const WorldOptions& options)
    : bullet_(std::make_unique<Bullet>()) {
  if (!(options.step_s > 0.0) || !(options.step_s <= 0.1)) throw std::invalid_argument("step_s must be in (0, 0.1] s");
  bullet_->options = options;
  bullet_->objects = scene.movable_objects;
  bullet_->world.setGravity(to_bt(options.gravity_mps2));
  bullet_->world.getSolverInfo().m_numIterations = options.solver_iterations;
  for (const scene::Collider& c : scene.colliders) {
    if (!options.static_region_m.isEmpty() && !options.static_region_m.intersects(c.world_bounds)) continue;
    bullet_->add_static(c, scene.materials.at(static_cast<std::size_t>(c.material_id)));
  }
  for (const scene::MovableObject& m : scene.movable_objects) bullet_->add_body(m);
}

WorldDynamics::~WorldDynamics() = default;

std::size_t WorldDynamics::object_count() const { return bullet_->bodies.size(); }
const scene::MovableObject& WorldDynamics::object(std::size_t i) const { return bullet_->objects.at(i); }
std::size_t WorldDynamics::static_collider_count() const { return bullet_->statics.size(); }
const WorldOptions& WorldDynamics::options() const { return bullet_->options; }

bool WorldDynamics::apply_force(std::size_t i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& point_m) {
  if (i >= bullet_->bodies.size() || !force_n.allFinite() || !point_m.allFinite()) return false;
  btRigidBody& body = *bullet_->bodies[i];
  body.applyForce(to_bt(force_n), to_bt(point_m) - body.getCenterOfMassPosition());
  return true;
}

bool WorldDynamics::apply_wrench(std::size_t i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm) {
  if (i >= bullet_->bodies.size() || !force_n.allFinite() || !torque_nm.allFinite()) return false;
  bullet_->bodies[i]->applyCentralForce(to_bt(force_n));
  bullet_->bodies[i]->applyTorque(to_bt(torque_nm));
  return true;
}

void WorldDynamics::applied(std::size_t i, Eigen::Vector3d& force_n, Eigen::Vector3d& torque_nm) const {
  const btRigidBody& body = *bullet_->bodies.at(i);
  force_n = to_eigen(body.getTotalForce());
  torque_nm = to_eigen(body.getTotalTorque());
}

void WorldDynamics::step() {
  // maxSubSteps 0: exactly one step of step_s (no interpolation, no catching up).
  bullet_->world.stepSimulation(btScalar(bullet_->options.step_s), 0);
  ++bullet_->steps;
}

int64_t WorldDynamics::step_count() const { return bullet_->steps; }
void WorldDynamics::restore_step_count(int64_t steps) { bullet_->steps = steps; }

ObjectState WorldDynamics::state(std::size_t i) const {
  const btRigidBody& body = *bullet_->bodies.at(i);
  const btTransform& t = body.getCenterOfMassTransform();
  const btQuaternion q = t.getRotation();
  ObjectState s;
  s.position_m = to_eigen(t.getOrigin());
  s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  s.linear_velocity_mps = to_eigen(body.getLinearVelocity());
  s.angular_velocity_radps = to_eigen(body.getAngularVelocity());
  return s;
}

bool WorldDynamics::set_state(std::size_t i, const ObjectState& s) {
  if (i >= bullet_->bodies.size() || !s.position_m.allFinite() || !s.orientation.coeffs().allFinite() ||
      !(s.orientation.norm() > 1e-6) || !s.linear_velocity_mps.allFinite() || !s.angular_velocity_radps.allFinite())
    return false;
  btRigidBody& body = *bullet_->bodies[i];
  const Eigen::Quaterniond q = s.orientation.normalized();
  const btTransform t(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                      to_bt(s.position_m));
  body.setCenterOfMassTransform(t);
  body.setInterpolationWorldTransform(t);
  body.setLinearVelocity(to_bt(s.linear_velocity_mps));
  body.setAngularVelocity(to_bt(s.angular_velocity_radps));
  body.setInterpolationLinearVelocity(to_bt(s.linear_velocity_mps));
  body.setInterpolationAngularVelocity(to_bt(s.angular_velocity_radps));
  body.clearForces();
  return true;
}

}  // namespace hx::world
