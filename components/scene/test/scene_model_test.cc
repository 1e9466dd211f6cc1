// scene_model: the scene YAML format, instancing transforms (unit scale, up
// axis, anchor, rpy / axis-angle, non-uniform scale), the per-file mesh cache,
// progress reporting and errors that name the file, line and key.
#include "hx/scene/scene_model.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hx/core/config.h"

namespace hx::scene {
namespace {

const std::string kModels = "/usr/share/assimp/models";

std::string scene_path(const std::string& name) {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root != nullptr ? root : "/work/main") + "/config/scenes/" + name;
}

// Writes `text` to a temporary scene file and returns its path.
std::string write_scene(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hx_scene_model_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const std::string kHeader =
    "mesh_root: " + kModels + "\n"
    "materials:\n"
    "  - {name: wood, glove_stiffness: 1.2, friction: 0.5}\n";

std::string load_error(const std::string& path) {
  try {
    load_scene(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneModel, SmallSceneHasOneColliderPerMeshInstanceAndBox) {
  std::vector<LoadProgress> progress;
  const SceneModel model = load_scene(scene_path("small.yaml"), [&](const LoadProgress& p) { progress.push_back(p); });
  EXPECT_EQ(model.name, "small");
  EXPECT_EQ(model.colliders.size(), 8u);  // 6 boxes + duck + wuson
  const ImportedFile duck = import_mesh_file(kModels + "/Collada/duck.dae");
  const ImportedFile wuson = import_mesh_file(kModels + "/PLY/Wuson.ply");
  EXPECT_EQ(model.triangle_count(), 6 * 12 + duck.meshes[0].triangles.size() + wuson.meshes[0].triangles.size());
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front().stage, "import");
  EXPECT_EQ(progress.back().stage, "done");
  // The book: 0.24 x 0.17 x 0.03 m, top surface at z = 0, rotated 10 degrees about z.
  const Collider& book = model.colliders[static_cast<std::size_t>(model.collider_id("book"))];
  EXPECT_NEAR(book.world_bounds.max().z(), 0.0, 1e-7);
  EXPECT_NEAR(book.world_bounds.min().z(), -0.03, 1e-7);
  const double c = std::cos(10.0 * M_PI / 180.0), s = std::sin(10.0 * M_PI / 180.0);
  EXPECT_NEAR(book.world_bounds.max().x(), 0.12 * c + 0.085 * s, 1e-6);
  EXPECT_EQ(model.materials[static_cast<std::size_t>(book.material_id)].name, "paper");
  EXPECT_NEAR(model.materials[static_cast<std::size_t>(book.material_id)].glove_stiffness, 0.8, 1e-12);
}

TEST(SceneModel, InstanceTransformMatchesIndependentComputation) {
  const std::string path = write_scene("transform.yaml", kHeader +
      "meshes:\n"
      "  - {name: duck, file: Collada/duck.dae, unit_scale: 0.1, up_axis: y, anchor: bottom_center}\n"
      "objects:\n"
      "  - {name: a, mesh: duck, material: wood, translation: [1, 2, 3], axis_angle: [0, 0, 1, 0.5], scale: [1, 2, 3]}\n"
      "  - {name: b, mesh: duck, material: wood, rpy: [0.1, 0.2, 0.3]}\n");
  MeshCache cache;
  const SceneModel model = load_scene(path, {}, &cache);
  EXPECT_EQ(cache.file_count(), 1u);  // instanced twice, imported once
  ASSERT_EQ(model.colliders.size(), 2u);
  const ImportedFile file = import_mesh_file(kModels + "/Collada/duck.dae");
  // Independent: y up -> z up is (x, y, z) -> (x, -z, y); then metres; then the
  // bottom centre of the bounds moves to the origin.
  std::vector<Eigen::Vector3d> model_frame;
  Eigen::AlignedBox3d b;
  for (const auto& v : file.meshes[0].vertices) {
    model_frame.emplace_back(0.1 * v.x(), -0.1 * v.z(), 0.1 * v.y());
    b.extend(model_frame.back());
  }
  const Eigen::Vector3d anchor(b.center().x(), b.center().y(), b.min().z());
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d rpy = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())).toRotationMatrix();
  for (std::size_t i = 0; i < model_frame.size(); i += 97) {
    const Eigen::Vector3d p = model_frame[i] - anchor;
    const Eigen::Vector3d expected_a = rz * Eigen::Vector3d(p.x(), 2 * p.y(), 3 * p.z()) + Eigen::Vector3d(1, 2, 3);
    EXPECT_LT((model.colliders[0].world_vertices[i].cast<double>() - expected_a).norm(), 1e-5) << i;
    EXPECT_LT((model.colliders[1].world_vertices[i].cast<double>() - rpy * p).norm(), 1e-5) << i;
  }
  EXPECT_NEAR(model.colliders[0].world_bounds.min().z(), 3.0, 1e-6);  // bottom on the translation
}

TEST(SceneModel, PaperScaleSceneHasAtLeastThePapersCounts) {
  const SceneModel model = load_scene(scene_path("paper_scale.yaml"));
  EXPECT_GE(model.triangle_count(), 898675u);
  EXPECT_GE(model.colliders.size(), 668u);
  const Collider& book = model.colliders[static_cast<std::size_t>(model.collider_id("book"))];
  EXPECT_NEAR(book.world_bounds.max().z(), 0.0, 1e-7);
}

TEST(SceneModelErrors, NameTheFileLineAndProblem) {
  const std::string missing = write_scene("missing.yaml", kHeader +
      "meshes:\n"
      "  - {name: m, file: OBJ/no_such_file.obj}\n"
      "objects:\n"
      "  - {name: a, mesh: m, material: wood}\n");
  std::string e = load_error(missing);
  EXPECT_NE(e.find("missing.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh file not found"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_file.obj"), std::string::npos) << e;

  const std::string broken = write_scene("broken.yaml", kHeader +
      "meshes:\n"
      "  - {name: m, file: invalid/malformed.obj}\n"
      "objects:\n"
      "  - {name: a, mesh: m, material: wood}\n");
  e = load_error(broken);
  EXPECT_NE(e.find("broken.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed.obj"), std::string::npos) << e;

  const std::string typo = write_scene("typo.yaml", kHeader +
      "objects:\n"
      "  - {name: a, box: [1, 1, 1], material: wood, translaton: [0, 0, 0]}\n");
  e = load_error(typo);
  EXPECT_NE(e.find("typo.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'translaton'"), std::string::npos) << e;

  const std::string stiff = write_scene("stiff.yaml",
      "materials:\n"
      "  - {name: wood, glove_stiffness: 1.7}\n"
      "objects:\n"
      "  - {name: a, box: [1, 1, 1], material: wood}\n");
  e = load_error(stiff);
  EXPECT_NE(e.find("stiff.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("glove_stiffness"), std::string::npos) << e;

  // Fuzz finding 6: a box side of 4e42 m had infinite vertices (the world is float).
  const std::string huge = write_scene("huge.yaml", kHeader +
      "objects:\n"
      "  - {name: a, box: [1, 1, 1], material: wood}\n"
      "  - {name: leg, box: [4444444444444444444444444444444444444444440.05, 0.05, 0.68], material: wood}\n");
  e = load_error(huge);
  EXPECT_NE(e.find("huge.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("beyond 1e5 m of the world origin or not finite"), std::string::npos) << e;
  const std::string far = write_scene("far.yaml", kHeader +
      "meshes:\n"
      "  - {name: m, file: PLY/cube.ply, unit_scale: 1000000}\n"
      "objects:\n"
      "  - {name: a, mesh: m, material: wood, translation: [0, 0, 0]}\n");
  e = load_error(far);
  EXPECT_NE(e.find("far.yaml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("'a/0"), std::string::npos) << e;

  const std::string material = write_scene("material.yaml", kHeader +
      "objects:\n"
      "  - {name: a, box: [1, 1, 1], material: steel}\n");
  e = load_error(material);
  EXPECT_NE(e.find("unknown material 'steel'"), std::string::npos) << e;

  const std::string axis = write_scene("axis.yaml", kHeader +
      "meshes:\n"
      "  - {name: m, file: PLY/Wuson.ply, up_axis: w}\n"
      "objects:\n"
      "  - {name: a, mesh: m, material: wood}\n");
  e = load_error(axis);
  EXPECT_NE(e.find("axis.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("'w'"), std::string::npos) << e;

  const std::string both = write_scene("both.yaml", kHeader +
      "objects:\n"
      "  - {name: a, box: [1, 1, 1], material: wood, rpy: [0, 0, 0], rpy_deg: [0, 0, 0]}\n");
  e = load_error(both);
  EXPECT_NE(e.find("only one of rpy"), std::string::npos) << e;
}

// Movable objects: a rigid body each, left out of the static colliders; the
// box's inertia m (b^2 + c^2) / 12 computed here by hand.
TEST(SceneModelMovable, ABoxGetsItsMassPropertiesAndIsNoStaticCollider) {
  const std::string path = write_scene("movable.yaml", kHeader +
      "objects:\n"
      "  - {name: table, box: [1.2, 0.8, 0.04], translation: [0, 0, -0.02], material: wood}\n"
      "  - name: crate\n"
      "    box: [0.1, 0.2, 0.3]\n"
      "    translation: [0.1, 0, 0.15]\n"
      "    rpy_deg: [0, 0, 30]\n"
      "    material: wood\n"
      "    movable: {mass_kg: 0.6, restitution: 0.2}\n"
      "  - {name: given, box: [0.1, 0.1, 0.1], material: wood,\n"
      "     movable: {mass_kg: 1, inertia_kg_m2: [0.002, 0.003, 0.004], friction: 0.3}}\n");
  const SceneModel model = load_scene(path);
  EXPECT_EQ(model.colliders.size(), 1u);
  EXPECT_EQ(model.collider_id("crate"), -1);
  ASSERT_EQ(model.movable_objects.size(), 2u);
  const MovableObject& crate = model.movable_objects[static_cast<std::size_t>(model.movable_id("crate"))];
  EXPECT_DOUBLE_EQ(crate.mass_kg, 0.6);
  EXPECT_NEAR(crate.inertia_kg_m2.x(), 0.6 * (0.04 + 0.09) / 12.0, 1e-15);
  EXPECT_NEAR(crate.inertia_kg_m2.y(), 0.6 * (0.01 + 0.09) / 12.0, 1e-15);
  EXPECT_NEAR(crate.inertia_kg_m2.z(), 0.6 * (0.01 + 0.04) / 12.0, 1e-15);
  EXPECT_DOUBLE_EQ(crate.friction, 0.5);  // the material's
  EXPECT_DOUBLE_EQ(crate.restitution, 0.2);
  EXPECT_EQ(crate.source_line, 6);  // the "- name: crate" line
  EXPECT_TRUE(crate.world_from_object.translation().isApprox(Eigen::Vector3d(0.1, 0, 0.15)));
  EXPECT_NEAR(Eigen::AngleAxisd(crate.world_from_object.linear()).angle(), 30.0 * M_PI / 180.0, 1e-12);
  const MovableObject& given = model.movable_objects[1];
  EXPECT_TRUE(given.inertia_kg_m2.isApprox(Eigen::Vector3d(0.002, 0.003, 0.004)));
  EXPECT_DOUBLE_EQ(given.friction, 0.3);
  EXPECT_DOUBLE_EQ(given.restitution, 0.0);
  // The static box keeps its exact shape for the physics engine.
  EXPECT_TRUE(model.colliders[0].is_box());
  EXPECT_TRUE(model.colliders[0].box_size_m.isApprox(Eigen::Vector3d(1.2, 0.8, 0.04)));
}

TEST(SceneModelMovable, BadValuesNameTheFileLineAndValue) {
  const auto error_of = [](const std::string& name, const std::string& object) {
    return load_error(write_scene(name, kHeader + "objects:\n" + object));
  };
  std::string e = error_of("mass.yaml", "  - {name: a, box: [1, 1, 1], material: wood, movable: {mass_kg: -2}}\n");
  EXPECT_NE(e.find("mass.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("mass_kg"), std::string::npos) << e;
  e = error_of("nomass.yaml", "  - {name: a, box: [1, 1, 1], material: wood, movable: {friction: 0.2}}\n");
  EXPECT_NE(e.find("nomass.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("mass_kg"), std::string::npos) << e;
  e = error_of("restitution.yaml",
               "  - {name: a, box: [1, 1, 1], material: wood, movable: {mass_kg: 1, restitution: 1.5}}\n");
  EXPECT_NE(e.find("restitution.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("restitution"), std::string::npos) << e;
  e = error_of("friction.yaml",
               "  - {name: a, box: [1, 1, 1], material: wood, movable: {mass_kg: 1, friction: -0.1}}\n");
  EXPECT_NE(e.find("friction.yaml:5"), std::string::npos) << e;
  e = error_of("inertia.yaml", "  - {name: a, box: [1, 1, 1], material: wood,\n"
                               "     movable: {mass_kg: 1, inertia_kg_m2: [0.1, 0.1, 0.5]}}\n");
  EXPECT_NE(e.find("inertia.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("0.500000 exceeds the sum"), std::string::npos) << e;
  e = error_of("negative.yaml", "  - {name: a, box: [1, 1, 1], material: wood,\n"
                                "     movable: {mass_kg: 1, inertia_kg_m2: [0.1, 0, 0.1]}}\n");
  EXPECT_NE(e.find("negative.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("principal moments"), std::string::npos) << e;
  e = error_of("key.yaml", "  - {name: a, box: [1, 1, 1], material: wood, movable: {mass_kg: 1, mas: 2}}\n");
  EXPECT_NE(e.find("key.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'mas'"), std::string::npos) << e;
  e = load_error(write_scene("mesh.yaml", kHeader +
                             "meshes:\n"
                             "  - {name: m, file: PLY/cube.ply}\n"
                             "objects:\n"
                             "  - {name: a, mesh: m, material: wood, movable: {mass_kg: 1}}\n"));
  EXPECT_NE(e.find("mesh.yaml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("only a box or a cylinder can be movable"), std::string::npos) << e;
  e = error_of("static_cylinder.yaml", "  - {name: a, cylinder: {radius_m: 0.06, height_m: 0.1}, material: wood}\n");
  EXPECT_NE(e.find("static_cylinder.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("a cylinder must be movable"), std::string::npos) << e;
  e = error_of("radius.yaml", "  - {name: a, cylinder: {radius_m: 0, height_m: 0.1}, material: wood, movable: {mass_kg: 1}}\n");
  EXPECT_NE(e.find("radius.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("radius_m"), std::string::npos) << e;
  e = error_of("both.yaml",
               "  - {name: a, box: [1, 1, 1], cylinder: {radius_m: 1, height_m: 1}, material: wood, movable: {mass_kg: 1}}\n");
  EXPECT_NE(e.find("both.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("exactly one of mesh, box or cylinder"), std::string::npos) << e;
}

// The seed 001 cylinder (r 60 mm, h 100 mm, 0.2 kg): a solid cylinder's
// principal moments, its bounding box as its size, upright on its z.
TEST(SceneModelMovable, CylinderTakesTheSolidCylindersInertia) {
  const SceneModel model = load_scene(write_scene(
      "cylinder.yaml", kHeader + "objects:\n"
                                 "  - {name: can, cylinder: {radius_m: 0.06, height_m: 0.1}, translation: [0, 0, 0.05],\n"
                                 "     material: wood, movable: {mass_kg: 0.2}}\n"));
  ASSERT_EQ(model.movable_objects.size(), 1u);
  const MovableObject& can = model.movable_objects[0];
  EXPECT_EQ(can.shape, MovableShape::cylinder);
  EXPECT_DOUBLE_EQ(can.radius_m(), 0.06);
  EXPECT_TRUE(can.box_size_m.isApprox(Eigen::Vector3d(0.12, 0.12, 0.1)));
  EXPECT_NEAR(can.inertia_kg_m2.x(), 0.2 * (3 * 0.0036 + 0.01) / 12.0, 1e-15);
  EXPECT_NEAR(can.inertia_kg_m2.y(), can.inertia_kg_m2.x(), 1e-15);
  EXPECT_NEAR(can.inertia_kg_m2.z(), 0.5 * 0.2 * 0.0036, 1e-15);
  EXPECT_TRUE(model.colliders.empty());
}

}  // namespace
}  // namespace hx::scene
