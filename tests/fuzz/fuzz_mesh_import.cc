// Fuzz target: the scene's mesh import, hx::scene::import_mesh_file(path)
// (assimp, triangulated), on arbitrary bytes. Input: byte 0 picks the file
// extension (modulo 8) among the formats hx scenes use (config/scenes:
// .ifc .glb .gltf .dae .zae .ply .obj .stl), the rest is the file, written
// to a scratch directory as mesh.<ext>.
//
// import_mesh_file throws std::runtime_error (documented) for a file assimp
// cannot read or without triangles; what it returns is what the scene
// service builds its Embree and FCL models from, so every triangle must
// index the vertices of its own mesh.
#include <exception>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "hx/scene/scene_model.h"

namespace {

constexpr const char* kExtensions[] = {".ifc", ".glb", ".gltf", ".dae", ".zae", ".ply", ".obj", ".stl"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path = hx::fuzz::scratch_dir() + "/mesh" + kExtensions[data[0] % 8];
  hx::fuzz::write_file(path, data + 1, size - 1);
  try {
    const hx::scene::ImportedFile file = hx::scene::import_mesh_file(path);
    HX_FUZZ_CHECK(!file.meshes.empty());
    for (const hx::scene::ImportedMesh& mesh : file.meshes) {
      HX_FUZZ_CHECK(!mesh.triangles.empty());
      const int n = static_cast<int>(mesh.vertices.size());
      for (const Eigen::Vector3i& t : mesh.triangles) HX_FUZZ_CHECK((t.array() >= 0).all() && (t.array() < n).all());
    }
  } catch (const std::runtime_error&) {
  }
  ::unlink(path.c_str());
  return 0;
}
