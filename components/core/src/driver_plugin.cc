#include "hx/core/driver_plugin.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace hx {

std::shared_ptr<DriverLibrary> DriverLibrary::open(const std::string& path) {
  // RTLD_NOW: a missing symbol is said here, not at the first cycle that
  // needs it. RTLD_LOCAL: the plugin's symbols (its own copies of the static
  // hx libraries) never interpose on the gateway's or another plugin's.
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw ConfigError(path + ": cannot load the driver plugin: " + (why ? why : "dlopen failed"));
  }
  dlerror();
  void* symbol = dlsym(handle, HX_DRIVER_ENTRY_SYMBOL);
  if (!symbol) {
    dlclose(handle);
    throw ConfigError(path + ": not an hx driver plugin: it has no " HX_DRIVER_ENTRY_SYMBOL
                             "() entry point (define it with HX_CABLE_DRIVER_PLUGIN or HX_DEXMO_DRIVER_PLUGIN)");
  }
  hx_driver_entry_fn entry = nullptr;
  static_assert(sizeof(entry) == sizeof(symbol));
  std::memcpy(&entry, &symbol, sizeof(entry));  // POSIX: a function's address as dlsym returns it
  return std::shared_ptr<DriverLibrary>(new DriverLibrary(path, handle, entry));
}

DriverLibrary::~DriverLibrary() {
  if (handle_) dlclose(handle_);
}

namespace {

/// The running executable's directory (/proc/self/exe), "." if unknown.
std::string running_executable_directory() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  buffer[n] = '\0';
  return std::filesystem::path(buffer).parent_path().string();
}

std::string layout_difference(const hx_driver_layout& plugin, const hx_driver_layout& gateway, const char* kind) {
  struct Field {
    const char* what;
    std::uint32_t hx_driver_layout::*member;
  };
  static const Field fields[] = {
      {"Reading size", &hx_driver_layout::reading_size},
      {"Reading alignment", &hx_driver_layout::reading_align},
      {"Command size", &hx_driver_layout::command_size},
      {"Command alignment", &hx_driver_layout::command_align},
      {"Truth size", &hx_driver_layout::truth_size},
      {"SimInput size", &hx_driver_layout::sim_input_size},
      {"driver context size", &hx_driver_layout::context_size},
      {"hx::ConfigNode size", &hx_driver_layout::config_node_size},
      {"YAML::Node size", &hx_driver_layout::yaml_node_size},
      {"hx::ConfigureResult size", &hx_driver_layout::configure_result_size},
      {"DeviceDriver size", &hx_driver_layout::driver_size},
  };
  for (const Field& f : fields)
    if (plugin.*f.member != gateway.*f.member)
      return std::string("its ") + kind + " " + f.what + " is " + std::to_string(plugin.*f.member) +
             " bytes, this gateway's " + std::to_string(gateway.*f.member);
  return "";
}

}  // namespace

std::vector<std::string> driver_plugin_directories() {
  std::vector<std::string> out;
  if (const char* path = std::getenv("HX_DRIVER_PATH"); path && *path) {
    std::string list = path;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) out.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  out.push_back((std::filesystem::path(running_executable_directory()) / ".." / "lib" / "hx" / "drivers")
                    .lexically_normal()
                    .string());
  return out;
}

std::string find_driver_plugin(const std::string& plugin, const std::string& config_file) {
  if (plugin.find('/') != std::string::npos) return resolve_relative_to(config_file, plugin);
  const std::vector<std::string> directories = driver_plugin_directories();
  std::error_code ec;
  std::string looked;
  for (const std::string& dir : directories) {
    const std::string candidate = dir + "/" + plugin;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    looked += (looked.empty() ? "" : ", ") + dir;
  }
  throw ConfigError("no driver plugin '" + plugin + "' in " + looked +
                    " (the plugin directories: $HX_DRIVER_PATH, then <exe>/../lib/hx/drivers; or give a path)");
}

void check_driver_info(const hx_driver_info* info, const std::string& label, const char* expected_kind,
                       const hx_driver_layout& expected_layout, const char* gateway) {
  if (!info) throw ConfigError(label + ": " HX_DRIVER_ENTRY_SYMBOL "() returned no driver info");
  if (info->interface_version != HX_DRIVER_INTERFACE_VERSION)
    throw ConfigError(label + ": built for driver interface version " + std::to_string(info->interface_version) +
                      ", but this " + gateway + " has version " + std::to_string(HX_DRIVER_INTERFACE_VERSION) +
                      ": rebuild the plugin against this hx");
  if (info->info_size != sizeof(hx_driver_info))
    throw ConfigError(label + ": its hx_driver_info is " + std::to_string(info->info_size) + " bytes, this " +
                      gateway + "'s " + std::to_string(sizeof(hx_driver_info)) + " (same version, other headers)");
  const std::string name = info->driver_name ? info->driver_name : "?";
  const std::string kind = info->device_kind ? info->device_kind : "?";
  if (kind != expected_kind)
    throw ConfigError(label + ": driver '" + name + "' is a " + kind + " driver; " + gateway + " drives " +
                      expected_kind + " devices");
  if (!info->cxx_abi || std::strcmp(info->cxx_abi, HX_DRIVER_CXX_ABI) != 0)
    throw ConfigError(label + ": built with the C++ library '" + (info->cxx_abi ? info->cxx_abi : "?") + "', " +
                      gateway + " with '" HX_DRIVER_CXX_ABI "' (docs/drivers.md, \"ABI\")");
  const std::string difference = layout_difference(info->layout, expected_layout, expected_kind);
  if (!difference.empty())
    throw ConfigError(label + ": " + difference + ": built against other hx headers; rebuild it against this hx");
  if (!info->create || !info->destroy) throw ConfigError(label + ": driver '" + name + "' has no factory");
}

ConfigNode parse_driver_key(const ConfigNode& driver, const ConfigNode& root, const std::vector<BuiltinDriver>& builtins,
                            DriverSource& source) {
  source = DriverSource{};
  source.where = driver.file() + ":" + std::to_string(driver.line()) + ": " + driver.key_path();
  if (driver.is_map()) {
    const std::string plugin = driver.get<std::string>("plugin");
    try {
      source.plugin_path = find_driver_plugin(plugin, driver.file());
    } catch (const ConfigError& e) {
      driver.child("plugin").fail(e.what());
    }
    return driver;
  }
  const std::string name = driver.as<std::string>();
  std::string known;
  for (const BuiltinDriver& b : builtins) {
    if (name == b.name) {
      source.builtin = name;
      return root.child(name);
    }
    known += (known.empty() ? "" : ", ") + std::string(b.name);
  }
  driver.fail("unknown driver '" + name + "' (built in: " + known + "; a plugin: driver: {plugin: libNAME.so, ...})");
}

}  // namespace hx
