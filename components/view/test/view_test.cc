// view_test: the live view's content against independent references — the
// display decimation against brute-force distances to the original meshes
// (a real scene: config/scenes/small.yaml, fixed-seed samples), the strings
// against attachment points composed by hand from the paper's layout and
// their lengths against tension::string_lengths, the Foxglove messages
// against hx's IDL decoder reading fastddsgen's serialization with the
// schema text a bridge or a recording carries.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <map>
#include <random>
#include <set>

#include "hx/cdr_decoder.h"
#include "hx/foxglovePubSubTypes.h"
#include "hx/idl_text.h"
#include "hx/view/view.h"

namespace hx::view {
namespace {

double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  // Brute force: the closest of the plane projection (if inside) and the three edges.
  const Eigen::Vector3d n = (b - a).cross(c - a);
  double best = std::numeric_limits<double>::infinity();
  if (n.norm() > 0.0) {
    const Eigen::Vector3d u = n.normalized();
    const Eigen::Vector3d q = p - u * u.dot(p - a);
    const double w0 = (b - a).cross(q - a).dot(n), w1 = (c - b).cross(q - b).dot(n), w2 = (a - c).cross(q - c).dot(n);
    if (w0 >= 0 && w1 >= 0 && w2 >= 0) best = (p - q).norm();
  }
  for (const auto& [s, e] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Eigen::Vector3d d = e - s;
    const double t = d.squaredNorm() > 0 ? std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (s + t * d)).norm());
  }
  return best;
}

TEST(DisplayMesh, ClusteredVerticesStayWithinACellOfTheOriginalSurface) {
  const scene::SceneModel model = scene::load_scene(std::string(HX_SOURCE_DIR) + "/config/scenes/small.yaml");
  const DecimatedScene decimated = decimate_scene(model, model.triangle_count() / 4);
  ASSERT_FALSE(decimated.meshes.empty());
  EXPECT_LE(decimated.triangles_out, model.triangle_count() / 4);
  EXPECT_GT(decimated.triangles_out, 0u);
  std::mt19937 rng(15);
  for (const DisplayMesh& mesh : decimated.meshes) {
    const double bound = mesh.cell_m * std::sqrt(3.0) + 1e-6;
    const int id = model.collider_id(mesh.name);
    ASSERT_GE(id, 0) << mesh.name;
    const scene::Collider& original = model.colliders[static_cast<std::size_t>(id)];
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    for (const uint32_t i : mesh.indices) ASSERT_LT(i, mesh.vertices.size());
    // Every display vertex (a sample of 50) is near the original surface.
    std::uniform_int_distribution<std::size_t> pick(0, mesh.vertices.size() - 1);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d v = mesh.vertices[pick(rng)].cast<double>();
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& t : original.triangles)
        nearest = std::min(nearest, point_triangle_distance(v, original.world_vertices[t[0]].cast<double>(),
                                                            original.world_vertices[t[1]].cast<double>(),
                                                            original.world_vertices[t[2]].cast<double>()));
      EXPECT_LE(nearest, bound) << mesh.name;
    }
    // Every original vertex (a sample of 50) has a display vertex within two cells.
    std::uniform_int_distribution<std::size_t> pick_original(0, original.world_vertices.size() - 1);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3f v = original.world_vertices[pick_original(rng)];
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& d : mesh.vertices) nearest = std::min(nearest, static_cast<double>((d - v).norm()));
      EXPECT_LE(nearest, 2.0 * bound) << mesh.name;
    }
  }
}

TEST(DisplayMesh, AFinerCellKeepsMoreAndACoarserFewer) {
  const scene::SceneModel model = scene::load_scene(std::string(HX_SOURCE_DIR) + "/config/scenes/small.yaml");
  std::size_t fine = 0, coarse = 0;
  for (const scene::Collider& c : model.colliders) {
    fine += cluster_vertices(c, 0.001).indices.size();
    coarse += cluster_vertices(c, 0.02).indices.size();
  }
  EXPECT_GT(fine, coarse);
  EXPECT_LE(fine / 3, model.triangle_count());
}

TEST(LiveView, StringsRunFromTheAnchorsToTheAttachmentsAndAreColouredByTension) {
  const tension::Geometry g = tension::make_geometry(0.4, 0.35, 0.3, 1.0, 40.0, 0.03, 0.09);
  tension::EffectorPose pose;
  pose.position_m = Eigen::Vector3d(0.03, -0.05, -0.1);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.4).normalized()));
  pose.grasp_radius_m = 0.07;
  LiveInputs in;
  LiveInputs::Platform& platform = in.platforms.emplace_back();
  platform.geometry = &g;
  platform.effector = pose;
  platform.tension_n = std::array<double, 8>{1, 40, 20.5, 10, 30, 5, 35, 15};
  const foxglove::SceneUpdate update = live_update(in, 1'700'000'000'123'456'789);
  const foxglove::SceneEntity* strings = nullptr;
  for (const auto& e : update.entities())
    if (e.id() == "platform_a/strings") strings = &e;
  ASSERT_NE(strings, nullptr);
  EXPECT_EQ(strings->frame_id(), "platform_a");
  EXPECT_EQ(strings->timestamp().sec(), 1'700'000'000u);
  EXPECT_EQ(strings->timestamp().nsec(), 123'456'789u);
  ASSERT_EQ(strings->lines().size(), 8u);
  // By hand (geometry.h, the paper's Fig. 2): strings 1,2 at P + r k, 3,4 at
  // P + r i, 5,6 at P - r k, 7,8 at P - r i (i, k: the effector's x, z axes).
  const Eigen::Matrix3d r = pose.orientation.toRotationMatrix();
  const Eigen::Vector3d by_hand[8] = {pose.position_m + 0.07 * r.col(2), pose.position_m + 0.07 * r.col(2),
                                      pose.position_m + 0.07 * r.col(0), pose.position_m + 0.07 * r.col(0),
                                      pose.position_m - 0.07 * r.col(2), pose.position_m - 0.07 * r.col(2),
                                      pose.position_m - 0.07 * r.col(0), pose.position_m - 0.07 * r.col(0)};
  const tension::StringArray lengths = tension::string_lengths(g, pose);
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& pts = strings->lines()[i].points();
    ASSERT_EQ(pts.size(), 2u);
    const Eigen::Vector3d a(pts[0].x(), pts[0].y(), pts[0].z()), b(pts[1].x(), pts[1].y(), pts[1].z());
    EXPECT_LT((a - g.frame_anchor[i]).norm(), 1e-12) << i;
    EXPECT_LT((b - by_hand[i]).norm(), 1e-12) << i;
    EXPECT_NEAR((b - a).norm(), lengths[i], 1e-12) << i;
  }
  const auto& tmin = strings->lines()[0].color();
  const auto& tmax = strings->lines()[1].color();
  const auto& mid = strings->lines()[2].color();
  EXPECT_EQ(tmin.b(), 1.0);
  EXPECT_EQ(tmin.r(), 0.0);
  EXPECT_EQ(tmax.r(), 1.0);
  EXPECT_EQ(tmax.b(), 0.0);
  EXPECT_NEAR(mid.g(), 1.0, 1e-12);
  const foxglove::base::Color bad = tension_color(std::nan(""), 1.0, 40.0);
  EXPECT_EQ(bad.b(), 1.0) << "a non-finite tension is drawn as Tmin, not as garbage";
}

// The hand: a skeleton through the inputs' points, each curve as given, a
// hit and a god object only where the scene gave one.
TEST(LiveView, TheHandIsDrawnWhereTheLookupPlacedIt) {
  const tension::Geometry g = tension::make_geometry(0.4, 0.35, 0.3, 1.0, 40.0, 0.03, 0.09);
  LiveInputs in;
  in.platforms.emplace_back().geometry = &g;
  std::array<LiveInputs::Finger, kFingers> hand;
  for (int f = 0; f < kFingers; ++f) {
    auto& finger = hand[static_cast<std::size_t>(f)];
    finger.base_world = Eigen::Vector3d(0.02 * f, 0.0, 0.1);
    finger.fingertip_world = Eigen::Vector3d(0.02 * f, 0.08, 0.05);
    finger.curve_world = {finger.fingertip_world, finger.fingertip_world + Eigen::Vector3d(0, -0.01, -0.02)};
    if (f == 2) finger.hit_world = Eigen::Vector3d(0.04, 0.07, 0.0);
  }
  in.hands.push_back({"right", hand});
  const foxglove::SceneUpdate update = live_update(in, 5);
  std::map<std::string, const foxglove::SceneEntity*> by_id;
  for (const auto& e : update.entities()) by_id[e.id()] = &e;
  ASSERT_TRUE(by_id.count("hand_right/model") && by_id.count("hand_right/curves") && by_id.count("hand_right/hits"));
  EXPECT_FALSE(by_id.count("platform_a/strings")) << "no effector, no strings";
  const auto& bones = by_id["hand_right/model"]->lines()[1].points();
  ASSERT_EQ(bones.size(), 10u);
  for (std::size_t f = 0; f < 5; ++f) {
    EXPECT_EQ(bones[2 * f].x(), hand[f].base_world.x());
    EXPECT_EQ(bones[2 * f + 1].y(), hand[f].fingertip_world.y());
  }
  EXPECT_EQ(by_id["hand_right/model"]->lines()[0].points().size(), 5u);  // the palm's loop
  EXPECT_EQ(by_id["hand_right/curves"]->lines().size(), 5u);
  ASSERT_EQ(by_id["hand_right/hits"]->spheres().size(), 1u);
  EXPECT_EQ(by_id["hand_right/hits"]->spheres()[0].pose().position().x(), 0.04);
  EXPECT_TRUE(by_id["hand_right/god_objects"]->spheres().empty());
}

// Several devices: each its own entities (named after it, in its own frame),
// its own colour and a text label naming it.
TEST(LiveView, EveryDeviceHasItsOwnEntitiesColourAndLabel) {
  const tension::Geometry g = tension::make_geometry(0.4, 0.35, 0.3, 1.0, 40.0, 0.03, 0.09);
  tension::EffectorPose pose;
  pose.grasp_radius_m = 0.07;
  LiveInputs in;
  for (const char* name : {"a", "b", "lab_2"}) {
    LiveInputs::Platform& p = in.platforms.emplace_back();
    p.name = name;
    p.geometry = &g;
    p.effector = pose;
  }
  for (const char* name : {"right", "left"}) {
    LiveInputs::Hand& h = in.hands.emplace_back();
    h.name = name;
    for (int f = 0; f < kFingers; ++f) h.fingers[static_cast<std::size_t>(f)].curve_world = {Eigen::Vector3d(0.01 * f, 0, 0)};
  }
  const foxglove::SceneUpdate update = live_update(in, 5);
  std::map<std::string, const foxglove::SceneEntity*> by_id;
  for (const auto& e : update.entities()) EXPECT_TRUE(by_id.emplace(e.id(), &e).second) << "twice: " << e.id();
  EXPECT_EQ(by_id.size(), 3u * 3u + 2u * 4u);
  const auto rgb = [](const foxglove::base::Color& c) { return std::array<double, 3>{c.r(), c.g(), c.b()}; };
  std::set<std::array<double, 3>> colours;
  for (const std::string p : {"a", "b", "lab_2"}) {
    for (const char* part : {"/frame", "/strings", "/effector"}) {
      ASSERT_TRUE(by_id.count("platform_" + p + part)) << p << part;
      EXPECT_EQ(by_id["platform_" + p + part]->frame_id(), "platform_" + p);
    }
    const foxglove::SceneEntity& frame = *by_id["platform_" + p + "/frame"];
    ASSERT_EQ(frame.texts().size(), 1u);
    EXPECT_EQ(frame.texts()[0].text(), "platform " + p);
    const auto ring = rgb(by_id["platform_" + p + "/effector"]->lines()[0].color());
    EXPECT_EQ(rgb(frame.texts()[0].color()), ring) << "the label in the device's colour";
    colours.insert(ring);
  }
  for (const std::string h : {"right", "left"}) {
    for (const char* part : {"/model", "/curves", "/hits", "/god_objects"}) {
      ASSERT_TRUE(by_id.count("hand_" + h + part)) << h << part;
      EXPECT_EQ(by_id["hand_" + h + part]->frame_id(), "world");
    }
    const foxglove::SceneEntity& model = *by_id["hand_" + h + "/model"];
    ASSERT_EQ(model.texts().size(), 1u);
    EXPECT_EQ(model.texts()[0].text(), "hand " + h);
    EXPECT_EQ(rgb(model.texts()[0].color()), rgb(model.lines()[0].color()));
    EXPECT_EQ(rgb(by_id["hand_" + h + "/curves"]->lines()[0].color()), rgb(model.lines()[0].color()));
    colours.insert(rgb(model.lines()[0].color()));
  }
  EXPECT_EQ(colours.size(), 5u) << "five devices, five colours";
  for (std::size_t i = 0; i < kDeviceColors; ++i)
    for (std::size_t j = 0; j < kDeviceColors; ++j) {
      if (i != j) EXPECT_NE(rgb(platform_color(i)), rgb(platform_color(j)));
      EXPECT_NE(rgb(platform_color(i)), rgb(hand_color(j)));
    }
}

// The scene's requested force: an arrow from the effector's centre along the
// force, 1 cm per newton; a force below 0.05 N keeps the entity (it replaces
// the last arrow) with no arrow. The strings are pixels wide and carry the
// colour scale's ends for a legend.
TEST(LiveView, TheRequestedForceIsAnArrowAtTheEffector) {
  const tension::Geometry g = tension::make_geometry(0.4, 0.35, 0.3, 1.0, 40.0, 0.03, 0.09);
  tension::EffectorPose pose;
  pose.position_m = Eigen::Vector3d(0.05, -0.02, 0.1);
  pose.grasp_radius_m = 0.07;
  LiveInputs in;
  LiveInputs::Platform& platform = in.platforms.emplace_back();
  platform.geometry = &g;
  platform.effector = pose;
  platform.tension_n = std::array<double, 8>{};
  platform.wrench_force_n = Eigen::Vector3d(0.0, 6.0, 8.0);  // 10 N
  std::map<std::string, foxglove::SceneEntity> by_id;
  const foxglove::SceneUpdate update = live_update(in, 5);
  for (const auto& e : update.entities()) by_id[e.id()] = e;
  ASSERT_TRUE(by_id.count("platform_a/wrench"));
  const foxglove::SceneEntity& wrench = by_id["platform_a/wrench"];
  EXPECT_EQ(wrench.frame_id(), "platform_a");
  ASSERT_EQ(wrench.arrows().size(), 1u);
  const foxglove::ArrowPrimitive& a = wrench.arrows()[0];
  EXPECT_NEAR(a.shaft_length() + a.head_length(), 0.10, 1e-12);
  EXPECT_EQ(a.pose().position().x(), 0.05);
  EXPECT_EQ(a.pose().position().z(), 0.1);
  const auto& o = a.pose().orientation();
  const Eigen::Vector3d along = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()) * Eigen::Vector3d::UnitX();
  EXPECT_LT((along - Eigen::Vector3d(0.0, 0.6, 0.8)).norm(), 1e-12);
  const foxglove::SceneEntity& strings = by_id["platform_a/strings"];
  for (const auto& l : strings.lines()) {
    EXPECT_TRUE(l.scale_invariant());
    EXPECT_EQ(l.thickness(), 4.0);
  }
  std::map<std::string, std::string> meta;
  for (const auto& kv : strings.metadata()) meta[kv.key()] = kv.value();
  EXPECT_DOUBLE_EQ(std::stod(meta["tension_min_n"]), 1.0);
  EXPECT_DOUBLE_EQ(std::stod(meta["tension_max_n"]), 40.0);

  platform.wrench_force_n = Eigen::Vector3d(0.0, 0.0, 0.01);
  by_id.clear();
  const foxglove::SceneUpdate weak = live_update(in, 6);
  for (const auto& e : weak.entities()) by_id[e.id()] = e;
  ASSERT_TRUE(by_id.count("platform_a/wrench"));
  EXPECT_TRUE(by_id["platform_a/wrench"].arrows().empty());
}

// The world's movable objects: a cube per object at its pose (a corner of
// the drawn cube, composed from the primitive's pose and size, lands on the
// object's own corner), labelled, greyed while hx_world is silent.
// A cylinder (the grasp and lift's) is drawn as Foxglove's cylinder, which
// stands on its z as hx_world's does, its bounding size (2 r, 2 r, h).
TEST(LiveView, AWorldCylinderIsACylinderPrimitive) {
  LiveInputs in;
  in.objects.push_back({"cylinder", Eigen::Vector3d(0.12, 0.12, 0.1),
                        Eigen::Isometry3d(Eigen::Translation3d(0.09, -0.08, 0.1)), true});
  const foxglove::SceneUpdate update = live_update(in, 5);
  ASSERT_EQ(update.entities().size(), 1u);
  const foxglove::SceneEntity& e = update.entities()[0];
  EXPECT_TRUE(e.cubes().empty());
  ASSERT_EQ(e.cylinders().size(), 1u);
  const foxglove::CylinderPrimitive& c = e.cylinders()[0];
  EXPECT_DOUBLE_EQ(c.size().x(), 0.12);
  EXPECT_DOUBLE_EQ(c.size().z(), 0.1);
  EXPECT_DOUBLE_EQ(c.bottom_scale(), 1.0);
  EXPECT_DOUBLE_EQ(c.top_scale(), 1.0);
  EXPECT_DOUBLE_EQ(c.pose().position().y(), -0.08);
  EXPECT_DOUBLE_EQ(c.pose().orientation().w(), 1.0);
}

TEST(LiveView, TheWorldsObjectsAreCubesAtTheirPoses) {
  LiveInputs in;
  EXPECT_TRUE(live_update(in, 5).entities().empty());  // no world, no entity
  LiveInputs::Object& box = in.objects.emplace_back();
  box.name = "box";
  box.size_m = Eigen::Vector3d(0.1, 0.06, 0.04);
  box.world_from_object = Eigen::Translation3d(0.2, -0.1, 0.05) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  in.objects.push_back({"crate", Eigen::Vector3d(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity()});
  const foxglove::SceneUpdate update = live_update(in, 5);
  ASSERT_EQ(update.entities().size(), 1u);
  const foxglove::SceneEntity& e = update.entities()[0];
  EXPECT_EQ(e.id(), "world/objects");
  EXPECT_EQ(e.frame_id(), "world");
  ASSERT_EQ(e.cubes().size(), 2u);
  ASSERT_EQ(e.texts().size(), 2u);
  EXPECT_EQ(e.texts()[0].text(), "box");
  EXPECT_EQ(e.texts()[1].text(), "crate");
  const foxglove::CubePrimitive& c = e.cubes()[0];
  const auto& q = c.pose().orientation();
  const Eigen::Isometry3d drawn = Eigen::Translation3d(c.pose().position().x(), c.pose().position().y(),
                                                       c.pose().position().z()) *
                                  Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  const Eigen::Vector3d corner(0.05, -0.03, 0.02);  // +x, -y, +z half edges
  const Eigen::Vector3d drawn_corner =
      drawn * Eigen::Vector3d(0.5 * c.size().x(), -0.5 * c.size().y(), 0.5 * c.size().z());
  EXPECT_LT((drawn_corner - box.world_from_object * corner).norm(), 1e-12);
  EXPECT_GT(e.texts()[0].pose().position().z(), 0.05 + 0.02);  // above the box
  ASSERT_EQ(e.metadata().size(), 1u);
  EXPECT_EQ(e.metadata()[0].value(), "true");
  const double live_blue = c.color().b();
  in.objects_live = false;
  const foxglove::SceneEntity silent = live_update(in, 6).entities().at(0);
  EXPECT_EQ(silent.metadata()[0].value(), "false");
  EXPECT_EQ(silent.cubes()[0].color().r(), silent.cubes()[0].color().b());  // grey
  EXPECT_NE(silent.cubes()[0].color().b(), live_blue);
}

// The frame tree as hx/frames/static gives it, each platform's effector on
// its own platform, and a platform the tree does not place yet at the world's origin.
TEST(LiveView, TransformsFollowTheFrameTreePerDevice) {
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() << 0.5, 0, 0.25;
  Eigen::Isometry3d ea = Eigen::Isometry3d::Identity(), eb = Eigen::Isometry3d::Identity();
  ea.translation().x() = 0.01;
  eb.translation().x() = 0.02;
  const std::vector<FrameLink> tree = {{"world", "platform_b", up},
                                       {"effector_a", "palm_right", Eigen::Isometry3d::Identity()},
                                       {"effector_b", "palm_left", Eigen::Isometry3d::Identity()}};
  const foxglove::FrameTransforms t = frame_transforms(tree, {{"a", ea}, {"b", eb}, {"c", std::nullopt}}, 3);
  std::map<std::string, std::pair<std::string, double>> parent_of;  // child -> parent, translation x
  for (const auto& x : t.transforms())
    EXPECT_TRUE(parent_of.emplace(x.child_frame_id(), std::pair{x.parent_frame_id(), x.translation().x()}).second)
        << x.child_frame_id();
  const std::map<std::string, std::pair<std::string, double>> expected = {
      {"platform_a", {"world", 0.0}},     {"platform_b", {"world", 0.5}},      {"platform_c", {"world", 0.0}},
      {"effector_a", {"platform_a", 0.01}}, {"effector_b", {"platform_b", 0.02}}, {"palm_right", {"effector_a", 0.0}},
      {"palm_left", {"effector_b", 0.0}}};
  EXPECT_EQ(parent_of, expected);
}

TEST(LiveView, DeviceListsAreCheckedNamingTheOptionAndTheValue) {
  EXPECT_EQ(device_list_error("--gloves", {"right"}), "");
  EXPECT_EQ(device_list_error("--gloves", {"right", "left", "left_2"}), "");
  EXPECT_EQ(device_list_error("--platforms", {}), "--platforms: at least one device name");
  const std::string bad = device_list_error("--gloves", {"right", "Left"});
  EXPECT_NE(bad.find("--gloves"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'Left'"), std::string::npos) << bad;
  EXPECT_EQ(device_list_error("--platforms", {"a", "b", "a"}), "--platforms: 'a' is given twice");
  EXPECT_NE(device_list_error("--platforms", {"a", ""}), "");
}

template <class PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

TEST(LiveView, TheMessagesDecodeWithTheSchemaTheyTravelWith) {
  const scene::SceneModel model = scene::load_scene(std::string(HX_SOURCE_DIR) + "/config/scenes/small.yaml");
  const DecimatedScene decimated = decimate_scene(model, 5000);
  foxglove::SceneUpdate meshes = scene_update(decimated, model.materials, 42);
  const std::string schema = self_contained_idl("foxglove::SceneUpdate");
  ASSERT_FALSE(schema.empty());
  const IdlTypes types = IdlTypes::parse(schema);  // on its own, as Foxglove gets it
  const Value v = types.decode("foxglove::SceneUpdate", serialize<foxglove::SceneUpdatePubSubType>(meshes));
  // One entity per material, holding every vertex and triangle of its colliders.
  std::map<int, std::pair<std::size_t, std::size_t>> per_material;  // vertices, indices
  for (const DisplayMesh& m : decimated.meshes) {
    per_material[m.material_id].first += m.vertices.size();
    per_material[m.material_id].second += m.indices.size();
  }
  ASSERT_EQ(v.find("entities")->items.size(), per_material.size());
  std::size_t k = 0;
  for (const auto& [id, counts] : per_material) {
    const Value& e = v.find("entities")->items[k++];
    EXPECT_EQ(e.find("frame_id")->text, "world");
    EXPECT_EQ(e.find("id")->text, "scene/" + model.materials[static_cast<std::size_t>(id)].name);
    const Value& tri = e.find("triangles")->items[0];
    EXPECT_EQ(tri.find("points")->items.size(), counts.first);
    EXPECT_EQ(tri.find("indices")->items.size(), counts.second);
    for (const Value& i : tri.find("indices")->items) ASSERT_LT(i.unsigned_integer, counts.first);
  }
  const DisplayMesh& m0 = decimated.meshes[0];  // the first mesh of the lowest material id comes first
  const Value& tri0 = v.find("entities")->items[0].find("triangles")->items[0];
  if (m0.material_id == per_material.begin()->first)
    EXPECT_EQ(tri0.find("points")->items[3].find("y")->real, static_cast<double>(m0.vertices[3].y()));
  EXPECT_EQ(v.find("deletions")->items[0].find("type")->text, "ALL");

  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.translation() << 0, 0, 0.25;
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<FrameLink> tree = {{"world", "platform_a", a}, {"effector_a", "palm_right", Eigen::Isometry3d::Identity()}};
  foxglove::FrameTransforms t = frame_transforms(tree, {{"a", b}}, 7);
  const IdlTypes ttypes = IdlTypes::parse(self_contained_idl("foxglove::FrameTransforms"));
  const Value tv = ttypes.decode("foxglove::FrameTransforms", serialize<foxglove::FrameTransformsPubSubType>(t));
  ASSERT_EQ(tv.find("transforms")->items.size(), 3u);
  EXPECT_EQ(tv.find("transforms")->items[0].find("child_frame_id")->text, "platform_a");
  EXPECT_EQ(tv.find("transforms")->items[0].find("translation.z")->real, 0.25);
  EXPECT_EQ(tv.find("transforms")->items[2].find("child_frame_id")->text, "effector_a");
  EXPECT_NEAR(tv.find("transforms")->items[2].find("rotation.z")->real, std::sin(0.25), 1e-15);
}

}  // namespace
}  // namespace hx::view
