// The IDL texts of the hx topic contract, embedded at build time from idl/.
#pragma once

#include <string>
#include <vector>

namespace hx {

struct IdlFile {
  const char* name;  // e.g. "hx/cable.idl"
  const char* text;
};

/// Every IDL file of idl/hx, in dependency order (common first).
const std::vector<IdlFile>& idl_files();

/// One self-contained IDL text (no #include) holding `type_name` (e.g.
/// "hx::CableState", "foxglove::SceneUpdate"): the file of that module that
/// defines it, with its includes inlined. Empty when no file of idl/hx
/// defines that type. This is the MCAP "omgidl" schema.
std::string self_contained_idl(const std::string& type_name);

/// All hx files concatenated without #include lines (every hx type).
std::string all_idl();

}  // namespace hx
