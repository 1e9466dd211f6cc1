#include "hx/scene/scene_model.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "hx/core/config.h"

namespace hx::scene {

namespace {

constexpr double kPi = 3.14159265358979323846;

void append_node_meshes(const aiScene& ai, const aiNode& node, const aiMatrix4x4& parent_from_file,
                        ImportedFile& out) {
  const aiMatrix4x4 file_from_node = parent_from_file * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *ai.mMeshes[node.mMeshes[k]];
    ImportedMesh imported;
    imported.name = mesh.mName.length > 0 ? mesh.mName.C_Str()
                                          : (std::string(node.mName.C_Str()) + "#" + std::to_string(k));
    imported.vertices.reserve(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = file_from_node * mesh.mVertices[v];
      imported.vertices.emplace_back(p.x, p.y, p.z);
    }
    imported.triangles.reserve(mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not colliders
      imported.triangles.emplace_back(static_cast<int>(face.mIndices[0]), static_cast<int>(face.mIndices[1]),
                                      static_cast<int>(face.mIndices[2]));
    }
    if (imported.triangles.empty()) continue;
    for (const auto& p : imported.vertices) out.bounds.extend(p.cast<double>());
    out.meshes.push_back(std::move(imported));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node_meshes(ai, *node.mChildren[c], file_from_node, out);
}

Eigen::Matrix3d rotation_to_z_up(const ConfigNode& node, const std::string& up_axis) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  if (up_axis == "z") return Eigen::Matrix3d::Identity();
  if (up_axis == "-z") return AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix();
  if (up_axis == "y") return AngleAxisd(kPi / 2, Vector3d::UnitX()).toRotationMatrix();
  if (up_axis == "-y") return AngleAxisd(-kPi / 2, Vector3d::UnitX()).toRotationMatrix();
  if (up_axis == "x") return AngleAxisd(-kPi / 2, Vector3d::UnitY()).toRotationMatrix();
  if (up_axis == "-x") return AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix();
  node.fail("expected one of x, y, z, -x, -y, -z, got '" + up_axis + "'");
}

/// A mesh entry of the YAML: the imported file brought to metres, z up,
/// anchored as requested ("model frame").
struct MeshDefinition {
  std::shared_ptr<const ImportedFile> file;
  Eigen::Affine3d model_from_file = Eigen::Affine3d::Identity();
};

Eigen::Vector3d read_vector3(const ConfigNode& node, const std::string& key) {
  const std::vector<double> v = node.get_vector(key, 3);
  return {v[0], v[1], v[2]};
}

Eigen::Matrix3d read_rotation(const ConfigNode& object) {
  const int given = int(object.has("rpy")) + int(object.has("rpy_deg")) + int(object.has("axis_angle"));
  if (given > 1) object.fail("give only one of rpy, rpy_deg, axis_angle");
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (object.has("rpy")) rpy = read_vector3(object, "rpy");
  if (object.has("rpy_deg")) rpy = read_vector3(object, "rpy_deg") * (kPi / 180.0);
  if (object.has("axis_angle")) {
    const std::vector<double> v = object.get_vector("axis_angle", 4);
    const Eigen::Vector3d axis(v[0], v[1], v[2]);
    if (!(axis.norm() > 1e-12)) object.child("axis_angle").fail("axis must be non-zero");
    return Eigen::AngleAxisd(v[3], axis.normalized()).toRotationMatrix();
  }
  // Roll about x, then pitch about y, then yaw about z (fixed axes): R = Rz Ry Rx.
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d read_scale(const ConfigNode& object) {
  if (!object.has("scale")) return Eigen::Vector3d::Ones();
  const ConfigNode s = object.child("scale");
  Eigen::Vector3d scale;
  if (s.is_sequence()) {
    scale = read_vector3(object, "scale");
  } else {
    scale.setConstant(s.as<double>());
  }
  if (!(scale.minCoeff() > 0.0) || !scale.allFinite()) s.fail("scale must be positive and finite");
  return scale;
}

void update_bounds(Collider& collider) {
  collider.world_bounds.setEmpty();
  for (const auto& p : collider.world_vertices) collider.world_bounds.extend(p.cast<double>());
}

/// The scene service works in single precision: every world vertex must be
/// finite and within kWorldLimitM of the origin (at 1e5 m a float still
/// resolves 8 mm). Fuzzing found a box side of 4e42 m accepted, its
/// vertices infinite (docs/reliability.md, finding 6).
constexpr double kWorldLimitM = 1e5;

void check_in_world(const Collider& c, const ConfigNode& object) {
  for (const Eigen::Vector3f& v : c.world_vertices) {
    if (v.allFinite() && v.cast<double>().cwiseAbs().maxCoeff() <= kWorldLimitM) continue;
    object.fail("a vertex of '" + c.name + "' lies at (" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " +
                std::to_string(v.z()) + ") m, beyond 1e5 m of the world origin or not finite: check its box, scale and "
                "translation, and the mesh's unit_scale and anchor (anchor: center brings a georeferenced model home)");
  }
}

/// An object's `movable:` section: a box's or a cylinder's mass, inertia,
/// friction and restitution (docs/scene.md, "Movable objects"). Bad values
/// fail at their line.
MovableObject read_movable(const ConfigNode& object, const ConfigNode& movable, const std::string& name,
                           const Material& material, int material_id, const Eigen::Vector3d& translation,
                           const Eigen::Matrix3d& rotation) {
  if (!movable.is_map()) movable.fail("expected a mapping {mass_kg, inertia_kg_m2, friction, restitution}");
  movable.expect_only_keys({"mass_kg", "inertia_kg_m2", "friction", "restitution"});
  if (object.has("mesh"))
    object.child("mesh").fail("only a box or a cylinder can be movable in this version (a mesh's mass properties are not done)");
  MovableObject m;
  m.name = name;
  m.material_id = material_id;
  m.source_line = object.line();
  m.world_from_object.translation() = translation;
  m.world_from_object.linear() = rotation;
  m.mass_kg = movable.get_in_range<double>("mass_kg", 1e-6, 1e4);
  if (object.has("cylinder")) {
    const ConfigNode cylinder = object.child("cylinder");
    if (!cylinder.is_map()) cylinder.fail("expected a mapping {radius_m, height_m} (the axis is the object's z)");
    cylinder.expect_only_keys({"radius_m", "height_m"});
    const double r = cylinder.get_in_range<double>("radius_m", 1e-4, 100.0);
    const double h = cylinder.get_in_range<double>("height_m", 1e-4, 100.0);
    m.shape = MovableShape::cylinder;
    m.box_size_m = Eigen::Vector3d(2.0 * r, 2.0 * r, h);
    const double lateral = m.mass_kg * (3.0 * r * r + h * h) / 12.0;
    m.inertia_kg_m2 = Eigen::Vector3d(lateral, lateral, 0.5 * m.mass_kg * r * r);
  } else {
    m.box_size_m = read_vector3(object, "box");
    if (!(m.box_size_m.minCoeff() > 0.0)) object.child("box").fail("box sizes must be positive");
    const Eigen::Vector3d s2 = m.box_size_m.cwiseProduct(m.box_size_m);
    m.inertia_kg_m2 = m.mass_kg / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
  }
  if (movable.has("inertia_kg_m2")) {
    const ConfigNode inertia = movable.child("inertia_kg_m2");
    const std::vector<double> v = movable.get_vector("inertia_kg_m2", 3);
    m.inertia_kg_m2 = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!m.inertia_kg_m2.allFinite() || !(m.inertia_kg_m2.minCoeff() > 0.0) || m.inertia_kg_m2.maxCoeff() > 1e6)
      inertia.fail("principal moments must be in (0, 1e6] kg m^2");
    // A rigid body's principal moments satisfy the triangle inequality.
    for (int k = 0; k < 3; ++k) {
      if (m.inertia_kg_m2[k] > m.inertia_kg_m2[(k + 1) % 3] + m.inertia_kg_m2[(k + 2) % 3] + 1e-12)
        inertia.fail("moment " + std::to_string(m.inertia_kg_m2[k]) +
                     " exceeds the sum of the other two: no rigid body has these principal moments");
    }
  }
  m.friction = movable.get_in_range_or<double>("friction", 0.0, 10.0, material.friction);
  m.restitution = movable.get_in_range_or<double>("restitution", 0.0, 1.0, 0.0);
  return m;
}

}  // namespace

int SceneModel::movable_id(const std::string& object_name) const {
  for (std::size_t i = 0; i < movable_objects.size(); ++i)
    if (movable_objects[i].name == object_name) return static_cast<int>(i);
  return -1;
}

std::size_t SceneModel::triangle_count() const {
  std::size_t n = 0;
  for (const auto& c : colliders) n += c.triangles.size();
  return n;
}

Eigen::AlignedBox3d SceneModel::world_bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& c : colliders) b.extend(c.world_bounds);
  return b;
}

int SceneModel::material_id(const std::string& material_name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == material_name) return static_cast<int>(i);
  return -1;
}

int SceneModel::collider_id(const std::string& collider_name) const {
  for (std::size_t i = 0; i < colliders.size(); ++i)
    if (colliders[i].name == collider_name) return static_cast<int>(i);
  return -1;
}

ImportedFile import_mesh_file(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  Assimp::Importer importer;
  // ValidateDataStructure runs before the other steps: some malformed files
  // (e.g. a binary PLY whose faces index past its vertices) import into a
  // scene that the later steps, and the colliders, would read out of bounds
  // (found by tests/fuzz/fuzz_mesh_import: a SEGV in assimp's post-processing).
  const aiScene* ai = importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (ai == nullptr || ai->mRootNode == nullptr) {
    throw std::runtime_error(std::string("assimp could not import '") + path + "': " + importer.GetErrorString());
  }
  ImportedFile out;
  out.path = path;
  append_node_meshes(*ai, *ai->mRootNode, aiMatrix4x4(), out);
  if (out.meshes.empty()) throw std::runtime_error("'" + path + "' contains no triangles");
  out.import_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::shared_ptr<const ImportedFile> MeshCache::get(const std::string& path) {
  for (const auto& f : files_)
    if (f->path == path) return f;
  auto file = std::make_shared<const ImportedFile>(import_mesh_file_isolated(path));
  spdlog::debug("scene: imported {} ({} meshes) in {:.3f} s", path, file->meshes.size(), file->import_seconds);
  files_.push_back(file);
  return file;
}

Collider make_box_collider(const std::string& name, const Eigen::Vector3d& size,
                           const Eigen::Isometry3d& world_from_box, int material_id) {
  Collider c;
  c.name = name;
  c.material_id = material_id;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    c.world_vertices.push_back((world_from_box * corner).cast<float>());
  }
  // Two triangles per face, wound counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    c.triangles.emplace_back(f[0], f[1], f[2]);
    c.triangles.emplace_back(f[0], f[2], f[3]);
  }
  update_bounds(c);
  c.box_size_m = size;
  c.world_from_box = world_from_box;
  return c;
}

SceneModel load_scene(const std::string& yaml_path, const LoadProgressCallback& progress, MeshCache* cache) {
  MeshCache private_cache;
  if (cache == nullptr) cache = &private_cache;
  const ConfigNode root = load_config(yaml_path);
  root.expect_only_keys({"name", "mesh_root", "materials", "meshes", "objects"});
  const std::filesystem::path yaml_dir = std::filesystem::absolute(yaml_path).parent_path();

  SceneModel model;
  model.source_file = yaml_path;
  model.name = root.get_or<std::string>("name", std::filesystem::path(yaml_path).stem().string());
  std::filesystem::path mesh_root = yaml_dir;
  if (root.has("mesh_root")) {
    mesh_root = std::filesystem::absolute(resolve_relative_to(yaml_path, root.get<std::string>("mesh_root")));
  }

  // Materials.
  const ConfigNode materials = root.child("materials");
  if (!materials.is_sequence() || materials.size() == 0) materials.fail("expected a non-empty list of materials");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const ConfigNode m = materials[i];
    m.expect_only_keys({"name", "glove_stiffness", "friction"});
    Material material;
    material.name = m.get<std::string>("name");
    if (model.material_id(material.name) >= 0) m.child("name").fail("duplicate material '" + material.name + "'");
    material.glove_stiffness = m.get_in_range<double>("glove_stiffness", 0.0, 1.5);
    material.friction = m.get_in_range_or<double>("friction", 0.0, 10.0, 0.5);
    model.materials.push_back(material);
  }

  // Mesh files.
  std::map<std::string, MeshDefinition> meshes;
  if (auto mesh_list = root.optional_child("meshes")) {
    if (!mesh_list->is_sequence()) mesh_list->fail("expected a list of meshes");
    for (std::size_t i = 0; i < mesh_list->size(); ++i) {
      const ConfigNode m = (*mesh_list)[i];
      m.expect_only_keys({"name", "file", "unit_scale", "up_axis", "anchor"});
      const std::string name = m.get<std::string>("name");
      if (meshes.count(name) != 0) m.child("name").fail("duplicate mesh '" + name + "'");
      const ConfigNode file_node = m.child("file");
      std::filesystem::path file = file_node.as<std::string>();
      if (!file.is_absolute()) file = mesh_root / file;
      if (progress) progress({"import", file.string(), i, mesh_list->size()});
      if (!std::filesystem::is_regular_file(file)) file_node.fail("mesh file not found: '" + file.string() + "'");
      MeshDefinition def;
      try {
        def.file = cache->get(std::filesystem::weakly_canonical(file).string());
      } catch (const std::runtime_error& e) {
        file_node.fail(e.what());
      }
      const double unit_scale = m.get_in_range_or<double>("unit_scale", 1e-9, 1e9, 1.0);
      const Eigen::Matrix3d z_up_from_file = rotation_to_z_up(m, m.get_or<std::string>("up_axis", "z"));
      Eigen::Affine3d fixed = Eigen::Affine3d::Identity();
      fixed.linear() = unit_scale * z_up_from_file;
      // Anchor: which point of the model's (z up, metres) bounding box becomes the model origin.
      Eigen::AlignedBox3d b;
      for (int c = 0; c < 8; ++c) b.extend(fixed * def.file->bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      const std::string anchor = m.get_or<std::string>("anchor", "file");
      Eigen::Vector3d origin = Eigen::Vector3d::Zero();
      if (anchor == "bottom_center") {
        origin = b.center();
        origin.z() = b.min().z();
      } else if (anchor == "center") {
        origin = b.center();
      } else if (anchor != "file") {
        m.child("anchor").fail("expected file, center or bottom_center, got '" + anchor + "'");
      }
      def.model_from_file = Eigen::Translation3d(-origin) * fixed;
      meshes[name] = def;
    }
    if (progress) progress({"import", "", mesh_list->size(), mesh_list->size()});
  }

  // Object instances.
  const ConfigNode objects = root.child("objects");
  if (!objects.is_sequence() || objects.size() == 0) objects.fail("expected a non-empty list of objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ConfigNode o = objects[i];
    o.expect_only_keys(
        {"name", "mesh", "box", "cylinder", "material", "translation", "rpy", "rpy_deg", "axis_angle", "scale", "movable"});
    const std::string name = o.get<std::string>("name");
    if (progress) progress({"instance", name, i, objects.size()});
    const std::string material_name = o.get<std::string>("material");
    const int material_id = model.material_id(material_name);
    if (material_id < 0) o.child("material").fail("unknown material '" + material_name + "'");
    const Eigen::Vector3d translation = o.has("translation") ? read_vector3(o, "translation") : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d rotation = read_rotation(o);
    if (o.has("cylinder") && !o.has("movable"))
      o.child("cylinder").fail("a cylinder must be movable in this version (a static one would need its triangles)");
    if (int(o.has("mesh")) + int(o.has("box")) + int(o.has("cylinder")) != 1)
      o.fail(o.has("movable") ? "give exactly one of mesh, box or cylinder" : "give exactly one of mesh or box");
    if (o.has("movable")) {
      // A rigid body for hx_world, not a static collider.
      if (model.movable_id(name) >= 0) o.child("name").fail("duplicate movable object '" + name + "'");
      if (o.has("scale")) o.child("scale").fail("a movable object takes its size from box: or cylinder:");
      model.movable_objects.push_back(read_movable(o, o.child("movable"), name, model.materials[material_id],
                                                   material_id, translation, rotation));
      check_in_world(make_box_collider(name, model.movable_objects.back().box_size_m,
                                       model.movable_objects.back().world_from_object, material_id),
                     o);
      continue;
    }
    if (o.has("box")) {
      if (o.has("scale")) o.child("scale").fail("a box takes its size from box: [x, y, z]");
      const Eigen::Vector3d size = read_vector3(o, "box");
      if (!(size.minCoeff() > 0.0)) o.child("box").fail("box sizes must be positive");
      Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
      world_from_box.translation() = translation;
      world_from_box.linear() = rotation;
      model.colliders.push_back(make_box_collider(name, size, world_from_box, material_id));
      check_in_world(model.colliders.back(), o);
      continue;
    }
    const std::string mesh_name = o.get<std::string>("mesh");
    const auto it = meshes.find(mesh_name);
    if (it == meshes.end()) o.child("mesh").fail("unknown mesh '" + mesh_name + "'");
    Eigen::Affine3d world_from_object = Eigen::Affine3d::Identity();
    world_from_object.translation() = translation;
    world_from_object.linear() = rotation * read_scale(o).asDiagonal();
    const Eigen::Affine3d world_from_file = world_from_object * it->second.model_from_file;
    const Eigen::Matrix3f linear = world_from_file.linear().cast<float>();
    const Eigen::Vector3f offset = world_from_file.translation().cast<float>();
    for (std::size_t k = 0; k < it->second.file->meshes.size(); ++k) {
      const ImportedMesh& mesh = it->second.file->meshes[k];
      Collider c;
      c.name = name + "/" + std::to_string(k) + ":" + mesh.name;
      c.material_id = material_id;
      c.world_vertices.reserve(mesh.vertices.size());
      for (const auto& p : mesh.vertices) c.world_vertices.push_back(linear * p + offset);
      c.triangles = mesh.triangles;  // positive scales and proper rotations keep the winding
      update_bounds(c);
      check_in_world(c, o);
      model.colliders.push_back(std::move(c));
    }
  }
  if (progress) progress({"done", model.name, objects.size(), objects.size()});
  spdlog::info("scene '{}': {} colliders, {} triangles from {} mesh files, {} movable objects", model.name,
               model.colliders.size(), model.triangle_count(), cache->file_count(), model.movable_objects.size());
  return model;
}

}  // namespace hx::scene
