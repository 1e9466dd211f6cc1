// import_mesh_file_isolated (src/isolated_import.cc) against the in-process
// import (the reference: the same triangles, bit for bit) and against the
// inputs that crash assimp itself (tests/fuzz/known_crashes/mesh_import): each
// ends as a valid mesh or a std::runtime_error, never as the end of this
// process.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "hx/scene/scene_model.h"

namespace hx::scene {
namespace {

std::string source_dir() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return dir ? dir : ".";
}

TEST(IsolatedImport, SameMeshesAsTheImportInProcess) {
  for (const char* model : {"/usr/share/assimp/models/PLY/Wuson.ply", "/usr/share/assimp/models/OBJ/spider.obj"}) {
    if (!std::filesystem::exists(model)) continue;
    const ImportedFile reference = import_mesh_file(model);
    const ImportedFile isolated = import_mesh_file_isolated(model);
    ASSERT_EQ(isolated.meshes.size(), reference.meshes.size()) << model;
    for (std::size_t i = 0; i < reference.meshes.size(); ++i) {
      EXPECT_EQ(isolated.meshes[i].name, reference.meshes[i].name);
      EXPECT_EQ(isolated.meshes[i].vertices, reference.meshes[i].vertices);
      EXPECT_EQ(isolated.meshes[i].triangles, reference.meshes[i].triangles);
    }
    EXPECT_TRUE(isolated.bounds.isApprox(reference.bounds)) << model;
    EXPECT_EQ(isolated.path, reference.path);
  }
}

TEST(IsolatedImport, AnUnreadableFileIsAnErrorNamingIt) {
  try {
    import_mesh_file_isolated("/nonexistent/mesh.ply");
    FAIL() << "imported a file that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.ply"), std::string::npos) << e.what();
  }
}

TEST(IsolatedImport, InputsThatCrashAssimpAreContained) {
  // The fuzz target's layout: byte 0 picks the extension, the rest is the file.
  const char* extensions[] = {".ifc", ".glb", ".gltf", ".dae", ".zae", ".ply", ".obj", ".stl"};
  const std::string dir = source_dir() + "/tests/fuzz/known_crashes/mesh_import";
  const std::string scratch = std::filesystem::temp_directory_path() / ("hx_isolated_import_" + std::to_string(getpid()));
  std::filesystem::create_directories(scratch);
  int inputs = 0, crashed = 0, errors = 0, imported = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty()) continue;
    ++inputs;
    const std::string path = scratch + "/" + entry.path().filename().string() +
                             extensions[static_cast<unsigned char>(bytes[0]) % 8];
    std::ofstream(path, std::ios::binary).write(bytes.data() + 1, static_cast<std::streamsize>(bytes.size() - 1));
    try {
      const ImportedFile file = import_mesh_file_isolated(path, 60.0);
      ++imported;
      for (const ImportedMesh& m : file.meshes)
        for (const Eigen::Vector3i& t : m.triangles)
          ASSERT_TRUE((t.array() >= 0).all() && (t.array() < static_cast<int>(m.vertices.size())).all()) << path;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      (what.find("assimp crashed") != std::string::npos ? crashed : errors)++;
    }
  }
  std::filesystem::remove_all(scratch);
  std::printf("[isolated import] %d known crash inputs: %d crashed assimp (contained), %d errors, %d imported\n",
              inputs, crashed, errors, imported);
  EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace hx::scene
