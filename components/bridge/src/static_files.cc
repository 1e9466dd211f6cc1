#include "hx/bridge/static_files.h"

#include <cstdlib>
#include <filesystem>
#include <utility>
#include <vector>

namespace hx::bridge {

namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::optional<std::string> resolve_static_path(const std::string& root, const std::string& resource) {
  if (root.empty() || resource.empty() || resource[0] != '/') return std::nullopt;
  std::string path = resource.substr(0, resource.find_first_of("?#"));
  std::string decoded;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '%') {
      if (i + 2 >= path.size() || hex_value(path[i + 1]) < 0 || hex_value(path[i + 2]) < 0) return std::nullopt;
      decoded.push_back(static_cast<char>(hex_value(path[i + 1]) * 16 + hex_value(path[i + 2])));
      i += 2;
    } else {
      decoded.push_back(path[i]);
    }
  }
  if (decoded.find('\0') != std::string::npos || decoded.find('\\') != std::string::npos) return std::nullopt;
  std::string out = root;
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  std::size_t start = 1;
  while (start <= decoded.size()) {
    const std::size_t end = std::min(decoded.find('/', start), decoded.size());
    const std::string part = decoded.substr(start, end - start);
    if (!part.empty()) {
      if (part[0] == '.') return std::nullopt;  // "..", ".", hidden files
      out += "/" + part;
    }
    start = end + 1;
  }
  if (decoded.back() == '/') out += "/index.html";
  return out;
}

std::string content_type_of(const std::string& path) {
  static const std::vector<std::pair<std::string, std::string>> types = {
      {".html", "text/html; charset=utf-8"},   {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},     {".json", "application/json"},
      {".map", "application/json"},            {".svg", "image/svg+xml"},
      {".png", "image/png"},                   {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},                 {".ico", "image/x-icon"},
      {".wasm", "application/wasm"},           {".txt", "text/plain; charset=utf-8"},
      {".glb", "model/gltf-binary"},
  };
  const std::string ext = std::filesystem::path(path).extension().string();
  for (const auto& [e, type] : types)
    if (e == ext) return type;
  return "application/octet-stream";
}

std::string default_web_root(const std::string& share_dir) {
  if (const char* env = std::getenv("HX_WEB_ROOT"); env && *env) return env;
  std::error_code ec;
  const std::string dir = share_dir + "/web";
  if (!share_dir.empty() && std::filesystem::is_directory(dir, ec)) return dir;
  return "";
}

}  // namespace hx::bridge
