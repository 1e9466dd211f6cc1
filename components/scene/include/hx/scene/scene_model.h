// The static scene of the haptic environment: colliders (world-space triangle
// meshes) and their haptic materials, loaded from a scene YAML file.
//
//   hx::scene::SceneModel model = hx::scene::load_scene("config/scenes/small.yaml");
//
// File format: see docs/scene.md. Meshes are imported with assimp once per
// file (a file instanced many times is read once); every mesh referenced by a
// node of the imported file, in every object instance, becomes one collider
// (as one Unity MeshCollider per mesh in the paper); every primitive box is one
// collider of 12 triangles.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hx::scene {

/// Haptic surface properties.
struct Material {
  std::string name;
  /// Dexmo driver stiffness parameter a in [0, 1.5] used when a finger
  /// touches this material (paper Sec. VII-B1).
  double glove_stiffness = 1.0;
  /// Coulomb friction coefficient (>= 0).
  double friction = 0.5;
};

/// One static collider: a triangle mesh in world coordinates (metres, z up).
struct Collider {
  std::string name;  ///< "<object>/<mesh name or index>"
  int material_id = 0;
  std::vector<Eigen::Vector3f> world_vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into world_vertices
  Eigen::AlignedBox3d world_bounds;
  /// A `box:` object: its size (m) and placement, so that a physics engine
  /// can collide with the exact box (hx_world); zero for a mesh.
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
  bool is_box() const { return box_size_m.minCoeff() > 0.0; }
};

/// An object marked `movable:` in the scene file: a rigid body whose dynamics
/// hx_world owns (docs/scene.md, "Movable objects"). It is not a static
/// collider. A box or an upright cylinder (the seed 001 grasp's) in this
/// version; a mesh's mass properties are not done.
enum class MovableShape { box, cylinder };
struct MovableObject {
  std::string name;
  int material_id = 0;
  MovableShape shape = MovableShape::box;
  /// A box's edges; a cylinder's bounding box (2 r, 2 r, h), its axis the object's z.
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  double radius_m() const { return 0.5 * box_size_m.x(); }
  /// The initial pose of the body frame: the centre of mass, principal axes.
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  double mass_kg = 0.0;
  /// Principal moments about the centre of mass, in the object's axes
  /// (given, or the solid box's m (b^2 + c^2) / 12; the solid cylinder's
  /// m (3 r^2 + h^2) / 12 about x and y, m r^2 / 2 about its axis).
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();
  double friction = 0.5;     ///< Coulomb coefficient (default: the material's)
  double restitution = 0.0;  ///< in [0, 1]
  int source_line = 0;       ///< the object's line in the scene file (for messages)
};

struct SceneModel {
  std::string name;
  std::string source_file;
  std::vector<Material> materials;
  std::vector<Collider> colliders;
  std::vector<MovableObject> movable_objects;

  std::size_t triangle_count() const;
  Eigen::AlignedBox3d world_bounds() const;
  int material_id(const std::string& material_name) const;  ///< -1 when absent
  int collider_id(const std::string& collider_name) const;  ///< -1 when absent
  int movable_id(const std::string& object_name) const;     ///< -1 when absent
};

/// Progress of load_scene, reported through LoadProgressCallback.
struct LoadProgress {
  std::string stage;     ///< "import", "instance", "done"
  std::string item;      ///< file or object being processed
  std::size_t done = 0;  ///< items finished in this stage
  std::size_t total = 0;
};
using LoadProgressCallback = std::function<void(const LoadProgress&)>;

/// A mesh file imported by assimp, in file coordinates with the file's node
/// transforms applied (one entry per node-mesh reference).
struct ImportedMesh {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};
struct ImportedFile {
  std::string path;
  std::vector<ImportedMesh> meshes;
  Eigen::AlignedBox3d bounds;  ///< of all vertices, file coordinates
  double import_seconds = 0.0;
};

/// Imports mesh files once each and keeps them in memory by absolute path.
class MeshCache {
 public:
  /// Returns the imported file; throws std::runtime_error with the assimp
  /// error text when the import fails.
  std::shared_ptr<const ImportedFile> get(const std::string& path);
  std::size_t file_count() const { return files_.size(); }

 private:
  std::vector<std::shared_ptr<const ImportedFile>> files_;
};

/// Imports one file with assimp (triangulated); throws std::runtime_error.
ImportedFile import_mesh_file(const std::string& path);

/// import_mesh_file in a child process (src/isolated_import.cc): a file that
/// crashes assimp, or keeps it busy longer than `timeout_s`, throws
/// std::runtime_error naming the file and the signal instead of ending the
/// caller. What MeshCache (and so every scene load) uses.
ImportedFile import_mesh_file_isolated(const std::string& path, double timeout_s = 300.0);

/// Loads a scene YAML file. Throws hx::ConfigError naming the file (and the
/// line and key) on a bad key, a missing mesh file or an assimp error.
/// `cache` may be shared between loads (nullptr: a private cache).
SceneModel load_scene(const std::string& yaml_path, const LoadProgressCallback& progress = {},
                      MeshCache* cache = nullptr);

/// The 12 triangles of an axis-aligned box of `size` centred at the origin
/// of its frame, placed by `world_from_box`.
Collider make_box_collider(const std::string& name, const Eigen::Vector3d& size,
                           const Eigen::Isometry3d& world_from_box, int material_id);

}  // namespace hx::scene
