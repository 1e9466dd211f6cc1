// Fuzz target: the scene file loader (config/scenes/*.yaml),
// hx::scene::load_scene(yaml_path). Input: the YAML text, written to a
// scratch directory as scenes/scene.yaml.
//
// Mesh imports are kept out of the executions: the loader is given a mesh
// cache that already holds the small meshes the seed scenes use
// (PLY/cube.ply, STL/triangle.stl and OBJ/box.obj under
// /usr/share/assimp/models, imported once at start; the seeds are the
// project's config/scenes/small.yaml with these in place of its duck and
// Wuson, whose thousands of vertices per instance made executions slow), so
// a scene naming them is instanced without assimp; arbitrary bytes through
// assimp are fuzz_mesh_import's. A scene naming another existing file still
// imports it (rare, and then slow).
//
// A bad file ends in an exception (hx::ConfigError, std::exception from
// yaml-cpp's conversions); an accepted scene must be usable by the scene
// service: every collider's triangles index its own vertices, every vertex
// and bound is finite, every material id names a material.
#include <spdlog/spdlog.h>

#include <exception>
#include <filesystem>
#include <string>

#include "fuzz_support.h"
#include "hx/scene/scene_model.h"

namespace scene = hx::scene;

namespace {

scene::MeshCache& cache() {
  static scene::MeshCache meshes;
  return meshes;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  for (const char* file : {"PLY/cube.ply", "STL/triangle.stl", "OBJ/box.obj"}) {
    const std::filesystem::path path = std::filesystem::path("/usr/share/assimp/models") / file;
    if (std::filesystem::is_regular_file(path)) cache().get(std::filesystem::weakly_canonical(path).string());
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = hx::fuzz::scratch_dir() + "/scenes/scene.yaml";
  hx::fuzz::write_file(path, data, size);
  try {
    const scene::SceneModel model = scene::load_scene(path, {}, &cache());
    HX_FUZZ_CHECK(!model.materials.empty() && !model.colliders.empty());
    for (const scene::Material& m : model.materials) {
      HX_FUZZ_CHECK(hx::fuzz::within(m.glove_stiffness, 0.0, 1.5) && hx::fuzz::within(m.friction, 0.0, 10.0));
    }
    for (const scene::Collider& c : model.colliders) {
      HX_FUZZ_CHECK(c.material_id >= 0 && c.material_id < static_cast<int>(model.materials.size()));
      const int n = static_cast<int>(c.world_vertices.size());
      for (const Eigen::Vector3i& t : c.triangles) HX_FUZZ_CHECK((t.array() >= 0).all() && (t.array() < n).all());
      for (const Eigen::Vector3f& v : c.world_vertices) HX_FUZZ_CHECK(v.allFinite());
      HX_FUZZ_CHECK(c.world_bounds.min().allFinite() && c.world_bounds.max().allFinite());
    }
  } catch (const std::exception&) {
  }
  return 0;
}
