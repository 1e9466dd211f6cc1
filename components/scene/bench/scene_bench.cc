// Scene service benchmarks on the paper-scale scene (config/scenes/paper_scale.yaml,
// >= 898,675 triangles across >= 668 colliders, as in the paper's Sec. IX).
//
//   BM_SceneLoad          YAML + assimp import + instancing (for reference)
//   BM_SceneBuild         Embree BVH build from the loaded meshes
//   BM_CurveQuery/embree  5 fingers x 127 segments, hand touching the book
//   BM_CurveQuery/bullet  same rays, btCollisionWorld::rayTest per segment
//   BM_CurveQuery/embree_boxes/N  the embree query, then the same curves
//                         against N of hx_world's moving boxes (per-object transforms)
//   BM_EffectorContact/fcl  sphere effector against the scene (FCL)
//   BM_HapticWrench/fcl   god object + wrench, in contact with the book
//   BM_HapticWrench/fcl_boxes/N  the same, then against N of hx_world's boxes
//   BM_HapticWrench/fcl_boxes_capsule/N  the same with a capsule effector
//
// The loaded scene and each engine's structures are lazily built statics, so
// the ctest smoke run (--benchmark_min_time=0.01) pays for them once.
#include <benchmark/benchmark.h>

#include <btBulletCollisionCommon.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../test/finger_arcs.h"
#include "hx/scene/contact.h"
#include "hx/scene/curve_query.h"
#include "hx/scene/scene_model.h"

namespace hx::scene {
namespace {

std::string paper_scene_path() {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root != nullptr ? root : "/work/main") + "/config/scenes/paper_scale.yaml";
}

const SceneModel& paper_model() {
  static const SceneModel model = [] {
    const auto start = std::chrono::steady_clock::now();
    SceneModel m = load_scene(paper_scene_path());
    std::fprintf(stderr, "paper-scale scene: %zu colliders, %zu triangles, loaded in %.3f s\n", m.colliders.size(),
                 m.triangle_count(), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return m;
  }();
  return model;
}

const CurveScene& paper_curve_scene() {
  static const CurveScene scene(paper_model());
  return scene;
}

// A fixed set of hand poses over the book (palm 4-7 cm above its top), cycled
// through by the benchmarks so that they are not one lucky case.
struct HandPoses {
  std::vector<testing::HandCurves> hands;
};
const HandPoses& hand_poses() {
  static const HandPoses poses = [] {
    HandPoses p;
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    p.hands.resize(32);
    for (auto& hand : p.hands)
      testing::make_hand_curves(hand, rng, 128, 0.055 + 0.015 * unit(rng),
                                Eigen::Vector2d(0.04 * unit(rng), 0.03 * unit(rng)));
    return p;
  }();
  return poses;
}

void BM_SceneLoad(benchmark::State& state) {
  for (auto _ : state) {
    SceneModel model = load_scene(paper_scene_path());
    benchmark::DoNotOptimize(model.colliders.data());
  }
}
BENCHMARK(BM_SceneLoad)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SceneBuild(benchmark::State& state) {
  const SceneModel& model = paper_model();
  for (auto _ : state) {
    CurveScene scene(model);
    benchmark::DoNotOptimize(scene.rtc_scene());
  }
  state.counters["triangles"] = static_cast<double>(model.triangle_count());
  state.counters["colliders"] = static_cast<double>(model.colliders.size());
}
BENCHMARK(BM_SceneBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CurveQueryEmbree(benchmark::State& state) {
  const CurveScene& scene = paper_curve_scene();
  const HandPoses& poses = hand_poses();
  CurveQueryWorkspace workspace(128);
  std::array<CurveHit, kFingerCount> hits;
  std::size_t pose = 0;
  double hit_count = 0.0;
  for (auto _ : state) {
    query_curves(scene, poses.hands[pose].views, workspace, hits);
    benchmark::DoNotOptimize(hits);
    for (const auto& h : hits) hit_count += h.hit ? 1.0 : 0.0;
    pose = (pose + 1) % poses.hands.size();
  }
  state.counters["hits_per_query"] = benchmark::Counter(hit_count / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_CurveQueryEmbree)->Name("BM_CurveQuery/embree")->Unit(benchmark::kMicrosecond);

// The static query and then N moving boxes (4-8 cm, random poses, fixed
// seed) over the region the hand poses' curves sweep, as the scene service
// runs them when hx_world publishes objects.
void BM_CurveQueryMovingBoxes(benchmark::State& state) {
  const CurveScene& scene = paper_curve_scene();
  const HandPoses& poses = hand_poses();
  Eigen::AlignedBox3d region;
  for (const auto& hand : poses.hands)
    for (const CurveView& v : hand.views)
      for (std::size_t i = 0; i < v.point_count; ++i) region.extend(v.world_from_curve * v.local_points[i]);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<MovingBox> boxes(static_cast<std::size_t>(state.range(0)));
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Eigen::Vector3d at = region.min() + region.sizes().cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    boxes[k].place(Eigen::Translation3d(at) *
                       Eigen::AngleAxisd(6.28 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1.0).normalized()),
                   Eigen::Vector3d(0.04 + 0.04 * unit(rng), 0.04 + 0.04 * unit(rng), 0.04 + 0.04 * unit(rng)));
    boxes[k].object_index = static_cast<int>(k);
  }
  CurveQueryWorkspace workspace(128);
  std::array<CurveHit, kFingerCount> hits;
  std::size_t pose = 0;
  double box_hits = 0.0;
  for (auto _ : state) {
    const auto& views = poses.hands[pose].views;
    query_curves(scene, views, workspace, hits);
    for (int f = 0; f < kFingerCount; ++f)
      query_curve_boxes(views[static_cast<std::size_t>(f)], boxes.data(), boxes.size(), hits[static_cast<std::size_t>(f)]);
    benchmark::DoNotOptimize(hits);
    for (const auto& h : hits) box_hits += h.object_index >= 0 ? 1.0 : 0.0;
    pose = (pose + 1) % poses.hands.size();
  }
  state.counters["box_hits_per_query"] = benchmark::Counter(box_hits / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_CurveQueryMovingBoxes)->Name("BM_CurveQuery/embree_boxes")->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

// Bullet baseline: one btBvhTriangleMeshShape per collider in a btCollisionWorld.
class BulletScene {
 public:
  explicit BulletScene(const SceneModel& model)
      : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &configuration_) {
    for (const Collider& c : model.colliders) {
      btIndexedMesh mesh;
      mesh.m_numTriangles = static_cast<int>(c.triangles.size());
      mesh.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(c.triangles.data());
      mesh.m_triangleIndexStride = 3 * sizeof(int);
      mesh.m_numVertices = static_cast<int>(c.world_vertices.size());
      mesh.m_vertexBase = reinterpret_cast<const unsigned char*>(c.world_vertices.data());
      mesh.m_vertexStride = 3 * sizeof(float);
      mesh.m_indexType = PHY_INTEGER;
      mesh.m_vertexType = PHY_FLOAT;
      auto arrays = std::make_unique<btTriangleIndexVertexArray>();
      arrays->addIndexedMesh(mesh, PHY_INTEGER);
      auto shape = std::make_unique<btBvhTriangleMeshShape>(arrays.get(), true);
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(shape.get());
      world_.addCollisionObject(object.get());
      arrays_.push_back(std::move(arrays));
      shapes_.push_back(std::move(shape));
      objects_.push_back(std::move(object));
    }
    world_.updateAabbs();
  }
  ~BulletScene() {
    for (auto& o : objects_) world_.removeCollisionObject(o.get());
  }
  // First hit per curve, segments in curve order, as the paper's Unity loop.
  int first_hit(const CurveView& curve) {
    btVector3 previous = to_bt(curve.world_from_curve * curve.local_points[0]);
    for (std::size_t i = 1; i < curve.point_count; ++i) {
      const btVector3 next = to_bt(curve.world_from_curve * curve.local_points[i]);
      btCollisionWorld::ClosestRayResultCallback callback(previous, next);
      world_.rayTest(previous, next, callback);
      if (callback.hasHit()) return static_cast<int>(i - 1);
      previous = next;
    }
    return -1;
  }

 private:
  static btVector3 to_bt(const Eigen::Vector3d& p) {
    return btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(p.y()), static_cast<btScalar>(p.z()));
  }
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_;
  std::vector<std::unique_ptr<btTriangleIndexVertexArray>> arrays_;
  std::vector<std::unique_ptr<btBvhTriangleMeshShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
};

BulletScene& paper_bullet_scene() {
  static BulletScene scene(paper_model());
  return scene;
}

void BM_CurveQueryBullet(benchmark::State& state) {
  BulletScene& scene = paper_bullet_scene();
  const HandPoses& poses = hand_poses();
  std::size_t pose = 0;
  double hit_count = 0.0;
  for (auto _ : state) {
    for (const CurveView& curve : poses.hands[pose].views) {
      const int segment = scene.first_hit(curve);
      benchmark::DoNotOptimize(segment);
      hit_count += segment >= 0 ? 1.0 : 0.0;
    }
    pose = (pose + 1) % poses.hands.size();
  }
  state.counters["hits_per_query"] = benchmark::Counter(hit_count / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_CurveQueryBullet)->Name("BM_CurveQuery/bullet")->Unit(benchmark::kMicrosecond);

// The platform's workspace: +-0.5 m around the origin (plus the effector radius).
const Eigen::AlignedBox3d kReachable(Eigen::Vector3d::Constant(-0.55), Eigen::Vector3d::Constant(0.55));

const ContactScene& paper_contact_scene() {
  static const ContactScene scene(paper_model(), kReachable);
  return scene;
}

void BM_ContactSceneBuild(benchmark::State& state) {
  const SceneModel& model = paper_model();
  std::size_t triangles = 0, colliders = 0;
  for (auto _ : state) {
    ContactScene scene(model, kReachable);
    benchmark::DoNotOptimize(&scene);
    triangles = scene.modelled_triangle_count();
    colliders = scene.modelled_collider_count();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["colliders"] = static_cast<double>(colliders);
}
BENCHMARK(BM_ContactSceneBuild)->Name("BM_ContactSceneBuild/fcl")->Unit(benchmark::kMillisecond)->UseRealTime();

// A 1 cm sphere effector circling over the book, 2 mm into its top surface.
Eigen::Isometry3d circling_pose(std::size_t frame, double radius_m, double depth_m) {
  const double angle = 0.01 * static_cast<double>(frame % 628);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.05 * std::cos(angle), 0.04 * std::sin(angle), radius_m - depth_m);
  return pose;
}

void BM_EffectorContactFcl(benchmark::State& state) {
  const ContactScene& scene = paper_contact_scene();
  ContactWorkspace workspace;
  EffectorShape shape;
  shape.radius_m = 0.01;
  EffectorContact contact;
  std::size_t frame = 0;
  double in_contact = 0.0;
  for (auto _ : state) {
    effector_contact(scene, shape, circling_pose(frame++, shape.radius_m, 0.002), 0.05, workspace, contact);
    benchmark::DoNotOptimize(contact);
    in_contact += contact.in_contact ? 1.0 : 0.0;
  }
  state.counters["in_contact"] = benchmark::Counter(in_contact / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_EffectorContactFcl)->Name("BM_EffectorContact/fcl")->Unit(benchmark::kMicrosecond);

void BM_HapticWrenchFcl(benchmark::State& state) {
  const ContactScene& scene = paper_contact_scene();
  ContactWorkspace workspace;
  HapticParameters parameters;
  parameters.proxy.radius_m = 0.01;
  GodObject god_object;
  EffectorSample sample;
  std::size_t frame = 0;
  for (auto _ : state) {
    sample.world_from_effector = circling_pose(frame++, parameters.proxy.radius_m, 0.002);
    const Wrench7 wrench = render_haptic_wrench(scene, parameters, sample, workspace, god_object);
    benchmark::DoNotOptimize(wrench);
  }
}
BENCHMARK(BM_HapticWrenchFcl)->Name("BM_HapticWrench/fcl")->Unit(benchmark::kMicrosecond);

// The same god object and wrench, then the effector against N of hx_world's
// boxes (4-8 cm, random poses, fixed seed) over the circle it sweeps, as the
// scene service answers an estimate when hx_world publishes objects
// (add_box_contacts: the coupling, the sum under one limit). The capsule's
// case (6 cm core along the effector z): its core point deepest in each box
// near it is a golden-section search.
template <bool kCapsule>
void BM_HapticWrenchFclBoxes(benchmark::State& state) {
  const ContactScene& scene = paper_contact_scene();
  ContactWorkspace workspace;
  HapticParameters parameters;
  parameters.proxy.radius_m = 0.01;
  EffectorShape shape;
  shape.radius_m = parameters.proxy.radius_m;
  if (kCapsule) {
    shape.kind = EffectorShape::Kind::kCapsule;
    shape.length_m = 0.06;
  }
  GodObject god_object;
  EffectorSample sample;
  sample.linear_velocity_m_per_s = Eigen::Vector3d(0.05, 0.0, 0.0);
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<MovingBox> boxes(static_cast<std::size_t>(state.range(0)));
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Eigen::Vector3d at(-0.08 + 0.16 * unit(rng), -0.06 + 0.12 * unit(rng), 0.06 * unit(rng));
    boxes[k].place(Eigen::Translation3d(at) *
                       Eigen::AngleAxisd(6.28 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1.0).normalized()),
                   Eigen::Vector3d(0.04 + 0.04 * unit(rng), 0.04 + 0.04 * unit(rng), 0.04 + 0.04 * unit(rng)));
    boxes[k].object_index = static_cast<int>(k);
  }
  BoxReactions reactions;
  std::size_t frame = 0;
  double touching = 0.0;
  for (auto _ : state) {
    sample.world_from_effector = circling_pose(frame++, parameters.proxy.radius_m, 0.002);
    const Wrench7 static_wrench = render_haptic_wrench(scene, parameters, sample, workspace, god_object);
    const Wrench7 wrench = add_box_contacts(static_wrench, shape, BoxCoupling{}, parameters.force_limit_n, sample,
                                            boxes.data(), boxes.size(), reactions);
    benchmark::DoNotOptimize(wrench);
    touching += static_cast<double>(reactions.count);
  }
  state.counters["boxes_touched"] = benchmark::Counter(touching / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_HapticWrenchFclBoxes<false>)->Name("BM_HapticWrench/fcl_boxes")->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HapticWrenchFclBoxes<true>)
    ->Name("BM_HapticWrench/fcl_boxes_capsule")
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hx::scene

BENCHMARK_MAIN();
