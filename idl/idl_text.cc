#include "hx/idl_text.h"

#include <regex>
#include <set>
#include <sstream>

namespace hx {

namespace {

const IdlFile* find_file(const std::string& name) {
  for (const IdlFile& f : idl_files())
    if (name == f.name) return &f;
  return nullptr;
}

// Appends `file` after its includes, each file once, without #include lines.
void inline_file(const IdlFile& file, std::set<std::string>& done, std::string& out) {
  if (!done.insert(file.name).second) return;
  std::istringstream in(file.text);
  std::string line;
  std::string own;
  static const std::regex include_line(R"re(^\s*#include\s+"([^"]+)")re");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, include_line)) {
      if (const IdlFile* dep = find_file(m[1].str())) inline_file(*dep, done, out);
      continue;
    }
    own += line + "\n";
  }
  out += "// ---- " + std::string(file.name) + "\n" + own;
}

bool defines_type(const IdlFile& file, const std::string& short_name) {
  const std::regex def("(struct|typedef\\s+\\w+)\\s+" + short_name + "\\b");
  return std::regex_search(std::string(file.text), def);
}

}  // namespace

std::string self_contained_idl(const std::string& type_name) {
  // "hx::CableState", "foxglove::SceneUpdate": a file of that module that defines the name.
  const std::string name = type_name.rfind("::", 0) == 0 ? type_name.substr(2) : type_name;
  const auto scope = name.find("::"), last = name.rfind("::");
  if (scope == std::string::npos) return {};
  const std::string module = name.substr(0, scope), short_name = name.substr(last + 2);
  const std::regex module_line("\\bmodule\\s+" + module + "\\b");
  for (const IdlFile& f : idl_files()) {
    if (!std::regex_search(std::string(f.text), module_line) || !defines_type(f, short_name)) continue;
    std::set<std::string> done;
    std::string out;
    inline_file(f, done, out);
    return out;
  }
  return {};
}

std::string all_idl() {
  std::set<std::string> done;
  std::string out;
  for (const IdlFile& f : idl_files()) inline_file(f, done, out);
  return out;
}

}  // namespace hx
