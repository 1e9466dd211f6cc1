#include "hx/world/resume_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hx::world {

bool write_resume_file(const std::string& path, const WorldSnapshot& snapshot) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "hx_world_resume 1\nstep %lld\nobjects %zu\n", static_cast<long long>(snapshot.step),
               snapshot.states.size());
  for (std::size_t i = 0; i < snapshot.states.size(); ++i) {
    const ObjectState& s = snapshot.states[i];
    std::fprintf(f, "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                 snapshot.names[i].c_str(), s.position_m.x(), s.position_m.y(), s.position_m.z(), s.orientation.w(),
                 s.orientation.x(), s.orientation.y(), s.orientation.z(), s.linear_velocity_mps.x(),
                 s.linear_velocity_mps.y(), s.linear_velocity_mps.z(), s.angular_velocity_radps.x(),
                 s.angular_velocity_radps.y(), s.angular_velocity_radps.z());
  }
  const bool ok = std::fflush(f) == 0 && std::ferror(f) == 0;
  std::fclose(f);
  if (!ok) return false;
  std::error_code e;
  std::filesystem::rename(tmp, path, e);
  return !e;
}

std::string read_resume_file(const std::string& path, WorldSnapshot& snapshot, bool& found) {
  std::ifstream in(path);
  found = static_cast<bool>(in);
  if (!found) return "";
  std::string word;
  int version = 0;
  std::size_t count = 0;
  if (!(in >> word >> version) || word != "hx_world_resume" || version != 1) return "line 1: not an hx_world resume file";
  long long step = 0;
  if (!(in >> word >> step) || word != "step" || step < 0) return "line 2: expected 'step N'";
  if (!(in >> word >> count) || word != "objects" || count > 100000) return "line 3: expected 'objects N'";
  snapshot = {};
  snapshot.step = step;
  for (std::size_t i = 0; i < count; ++i) {
    std::string name;
    double v[13];
    if (!(in >> name)) return "line " + std::to_string(4 + i) + ": missing object";
    for (double& x : v)
      if (!(in >> x)) return "line " + std::to_string(4 + i) + ": expected 13 numbers after '" + name + "'";
    ObjectState s;
    s.position_m = {v[0], v[1], v[2]};
    s.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
    s.linear_velocity_mps = {v[7], v[8], v[9]};
    s.angular_velocity_radps = {v[10], v[11], v[12]};
    snapshot.names.push_back(name);
    snapshot.states.push_back(s);
  }
  return "";
}

}  // namespace hx::world
