#pragma once
#include <cstdlib>
#include <string>

inline std::string hx_source_path(const std::string& relative) {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root ? root : HX_SOURCE_DIR_FALLBACK) + "/" + relative;
}
