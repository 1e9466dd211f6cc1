// Device drivers as plugins: the C entry point a driver's shared object
// exports, the loader every gateway uses, and the wrapper that contains a
// driver's exceptions (docs/drivers.md; conventions.md 3 and 14).
//
//   A plugin (a lab's own units)           The gateway
//     class MyUnits : public CableDriver     driver: {plugin: libmy_units.so, port: /dev/ttyUSB0}
//     HX_CABLE_DRIVER_PLUGIN(MyUnits,        -> load_driver_library(): dlopen(RTLD_NOW | RTLD_LOCAL),
//                            "my_units")        dlsym("hx_driver_entry"), check_driver_info()
//                                            -> ContainedDriver<CableDriver>(create(context))
//
// The entry point. A plugin exports one C function, `hx_driver_entry`, that
// returns its hx_driver_info: the interface version it was built for, its
// device kind ("cable", "dexmo"), the layouts of the types that cross the
// boundary, a factory and a destroy function. The symbol's name and the
// first member of hx_driver_info (interface_version) never change, so that
// a plugin of any version is named with its version when it is refused.
// The built-in simulations register the same hx_driver_info (a table of
// entry functions instead of dlsym): every test runs the same checks, the
// same factory and the same containment as a lab's hardware.
//
// The C++ ABI across the boundary. The driver interface is a C++ class
// (DeviceDriver, hx/core/device.h): its vtable, the Reading / Command types
// and hx::ConfigNode (a yaml-cpp node, std::string, std::shared_ptr) cross
// the .so boundary as they are. That holds when the plugin and the gateway
// are built with the same C++ standard library and its ABI (libstdc++ with
// the C++11 string ABI on Debian; GCC or Clang alike) against the same hx
// headers. hx_driver_info says which (cxx_abi) and the sizes and alignments
// of the crossing types (layout), and the loader refuses any difference;
// HX_DRIVER_INTERFACE_VERSION is raised with any change to the interface or
// to those types that keeps their sizes.
//
// Linking. The hx libraries are static (built position independent); a
// plugin links the ones it uses (hx_core_util, say) into itself and hides
// them (-Wl,--exclude-libs,ALL: hx_add_driver_plugin), and the gateways
// export nothing (no -rdynamic). Each side runs its own copy of, e.g.,
// ConfigNode's code on the one layout; yaml-cpp, spdlog and libstdc++ are
// shared libraries, loaded once, so a YAML node, a log line or an exception
// is the same object on both sides.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "hx/core/config.h"
#include "hx/core/device.h"

// ---------------------------------------------------------------------------
// The C boundary.

/// Raised with any change to DeviceDriver, hx_driver_info or the types that
/// cross the boundary (the Reading / Command / Truth / SimInput / context of
/// a device kind, ConfigNode, ConfigureResult).
#define HX_DRIVER_INTERFACE_VERSION 1u
#define HX_DRIVER_ENTRY_SYMBOL "hx_driver_entry"

/// The standard library and its ABI the driver's C++ types were built with.
#if defined(_LIBCPP_VERSION)
#define HX_DRIVER_CXX_ABI "libc++"
#elif defined(__GLIBCXX__) && defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
#define HX_DRIVER_CXX_ABI "libstdc++ cxx11"
#elif defined(__GLIBCXX__)
#define HX_DRIVER_CXX_ABI "libstdc++ pre-cxx11"
#else
#define HX_DRIVER_CXX_ABI "unknown"
#endif

extern "C" {

/// sizeof / alignof of each type that crosses the boundary.
struct hx_driver_layout {
  std::uint32_t reading_size, reading_align;
  std::uint32_t command_size, command_align;
  std::uint32_t truth_size, sim_input_size;
  std::uint32_t context_size;       // the device kind's construction context
  std::uint32_t config_node_size;   // hx::ConfigNode, configure()'s argument
  std::uint32_t yaml_node_size;     // YAML::Node inside it
  std::uint32_t configure_result_size;
  std::uint32_t driver_size;        // the DeviceDriver base (its vtable pointer)
};

/// A simulation: lockstep clocks and simulated-world inputs are allowed.
#define HX_DRIVER_SIMULATED 1u

struct hx_driver_info {
  std::uint32_t interface_version;  // always first: HX_DRIVER_INTERFACE_VERSION of the plugin's build
  std::uint32_t info_size;          // sizeof(hx_driver_info) of that version
  const char* device_kind;          // "cable" | "dexmo"
  const char* driver_name;          // for messages and the log
  const char* cxx_abi;              // HX_DRIVER_CXX_ABI
  std::uint32_t flags;              // HX_DRIVER_SIMULATED
  hx_driver_layout layout;
  /// A new driver (a DeviceDriver of the kind, as void*) on the kind's
  /// context; nullptr with a message in `error` when it cannot be built.
  void* (*create)(void* context, char* error, std::size_t error_size);
  /// Deletes a driver create() returned (the plugin's own delete).
  void (*destroy)(void* driver);
};

/// The exported function's type.
typedef const hx_driver_info* (*hx_driver_entry_fn)(void);

}  // extern "C"

namespace hx {

/// A device kind, as a gateway and its plugins agree on it, e.g.
///   struct CableDriverKind { using Interface = CableDriver; using Context = CableDriverContext;
///                            static constexpr const char* kName = "cable"; };
template <class Kind>
hx_driver_layout driver_layout() {
  using I = typename Kind::Interface;
  return {static_cast<std::uint32_t>(sizeof(typename I::Reading)),
          static_cast<std::uint32_t>(alignof(typename I::Reading)),
          static_cast<std::uint32_t>(sizeof(typename I::Command)),
          static_cast<std::uint32_t>(alignof(typename I::Command)),
          static_cast<std::uint32_t>(sizeof(typename I::Truth)),
          static_cast<std::uint32_t>(sizeof(typename I::SimInput)),
          static_cast<std::uint32_t>(sizeof(typename Kind::Context)),
          static_cast<std::uint32_t>(sizeof(ConfigNode)),
          static_cast<std::uint32_t>(sizeof(YAML::Node)),
          static_cast<std::uint32_t>(sizeof(ConfigureResult)),
          static_cast<std::uint32_t>(sizeof(I))};
}

namespace detail {
template <class Kind, class Driver>
void* create_driver(void* context, char* error, std::size_t error_size) noexcept {
  try {
    typename Kind::Interface* driver = new Driver(*static_cast<typename Kind::Context*>(context));
    return driver;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
  } catch (...) {
    std::snprintf(error, error_size, "unknown exception");
  }
  return nullptr;
}
template <class Kind>
void destroy_driver(void* driver) noexcept {
  delete static_cast<typename Kind::Interface*>(driver);
}
}  // namespace detail

/// The hx_driver_info of `Driver` (constructed from `const Kind::Context&`).
template <class Kind, class Driver>
const hx_driver_info* driver_info(const char* driver_name, std::uint32_t flags = 0) {
  static const hx_driver_info info = {HX_DRIVER_INTERFACE_VERSION,
                                      static_cast<std::uint32_t>(sizeof(hx_driver_info)),
                                      Kind::kName,
                                      driver_name,
                                      HX_DRIVER_CXX_ABI,
                                      flags,
                                      driver_layout<Kind>(),
                                      &detail::create_driver<Kind, Driver>,
                                      &detail::destroy_driver<Kind>};
  return &info;
}

}  // namespace hx

/// Defines the plugin's entry point: one per shared object, at namespace scope.
#define HX_DRIVER_PLUGIN(KIND, DRIVER, NAME, FLAGS)                                                \
  extern "C" __attribute__((visibility("default"))) const hx_driver_info* hx_driver_entry(void) { \
    return ::hx::driver_info<KIND, DRIVER>(NAME, FLAGS);                                          \
  }

// ---------------------------------------------------------------------------
// The gateway's side.

namespace hx {

/// A dlopen()ed driver plugin; dlclose()d when the last driver it made is gone.
class DriverLibrary {
 public:
  /// dlopen(path, RTLD_NOW | RTLD_LOCAL) and dlsym(hx_driver_entry). Throws
  /// ConfigError "PATH: REASON" (dlerror's text, or the missing entry point).
  static std::shared_ptr<DriverLibrary> open(const std::string& path);
  ~DriverLibrary();
  DriverLibrary(const DriverLibrary&) = delete;
  DriverLibrary& operator=(const DriverLibrary&) = delete;

  const std::string& path() const { return path_; }
  hx_driver_entry_fn entry() const { return entry_; }

 private:
  DriverLibrary(std::string path, void* handle, hx_driver_entry_fn entry)
      : path_(std::move(path)), handle_(handle), entry_(entry) {}
  std::string path_;
  void* handle_;
  hx_driver_entry_fn entry_;
};

/// Where a plugin named without a directory is looked for, in order: each
/// entry of $HX_DRIVER_PATH (':'-separated), then <exe>/../lib/hx/drivers
/// (an installed tree under any prefix; build/lib/hx/drivers beside build/bin).
std::vector<std::string> driver_plugin_directories();

/// `plugin` as a file: a name with a '/' is a path (relative to the
/// directory of `config_file`); a bare name is the first file of that name
/// in driver_plugin_directories(). Throws ConfigError naming where it looked.
std::string find_driver_plugin(const std::string& plugin, const std::string& config_file);

/// Refuses an hx_driver_info that this gateway cannot run: another
/// interface version, device kind, C++ ABI or layout. Throws ConfigError
/// "LABEL: REASON" (LABEL: the plugin's file, or "built-in driver 'sim'").
void check_driver_info(const hx_driver_info* info, const std::string& label, const char* expected_kind,
                       const hx_driver_layout& expected_layout, const char* gateway);

/// What the gateway's containment needs to know of a driver call that threw.
struct DriverExceptions {
  std::uint64_t count = 0;
  char last[256] = {};  // the last what(), truncated (copied without allocating)
};

/// The driver a gateway runs: the plugin's (or built-in) driver behind the
/// same interface, destroyed by the plugin's own destroy function before the
/// library is closed. Every call that throws is caught here: counted, its
/// message kept, and answered as hardware_error (configure: !ok), so that
/// the gateway's loop never unwinds through a driver (docs/drivers.md).
template <class Interface>
class ContainedDriver final : public Interface {
 public:
  using typename Interface::Command;
  using typename Interface::Reading;
  using typename Interface::SimInput;
  using typename Interface::Truth;

  /// `driver` from info.create; `library` null for a built-in driver.
  ContainedDriver(std::shared_ptr<DriverLibrary> library, const hx_driver_info& info, Interface* driver,
                  std::string label)
      : library_(std::move(library)), info_(info), driver_(driver), label_(std::move(label)) {}
  ~ContainedDriver() override { info_.destroy(driver_); }  // then library_: the code stays until here

  ConfigureResult configure(const ConfigNode& section) override {
    try {
      ConfigureResult result = driver_->configure(section);
      if (!result.ok && result.message.empty()) result.message = "configure failed (no message)";
      return result;
    } catch (const std::exception& e) {
      note(e.what());
      return {false, std::string("configure threw: ") + e.what()};
    } catch (...) {
      note("unknown exception");
      return {false, "configure threw an unknown exception"};
    }
  }
  DriverStatus activate(std::int64_t now_ns) override {
    return contain([&] { return driver_->activate(now_ns); });
  }
  DriverStatus read(std::int64_t now_ns, Reading& reading) override {
    return contain([&] { return driver_->read(now_ns, reading); });
  }
  DriverStatus write(std::int64_t now_ns, const Command& command) override {
    return contain([&] { return driver_->write(now_ns, command); });
  }
  DriverStatus deactivate(std::int64_t now_ns) override {
    return contain([&] { return driver_->deactivate(now_ns); });
  }
  const Truth* ground_truth() const override { return driver_->ground_truth(); }
  SimInput* sim_input() override { return driver_->sim_input(); }

  const DriverExceptions& exceptions() const { return exceptions_; }
  const hx_driver_info& info() const { return info_; }
  bool simulated() const { return (info_.flags & HX_DRIVER_SIMULATED) != 0; }
  /// The plugin's file, or "built-in driver 'NAME'".
  const std::string& label() const { return label_; }

 private:
  template <class F>
  DriverStatus contain(F&& call) noexcept {
    try {
      return call();
    } catch (const std::exception& e) {
      note(e.what());
    } catch (...) {
      note("unknown exception");
    }
    return DriverStatus::hardware_error;
  }
  void note(const char* what) noexcept {
    ++exceptions_.count;
    std::snprintf(exceptions_.last, sizeof(exceptions_.last), "%s", what);
  }

  std::shared_ptr<DriverLibrary> library_;  // released last
  const hx_driver_info& info_;              // in the library (or the gateway's own table)
  Interface* driver_;
  std::string label_;
  DriverExceptions exceptions_;
};

/// Where a gateway's driver comes from: a built-in entry (`driver: sim`) or
/// a plugin file (`driver: {plugin: ...}`).
struct DriverSource {
  std::string builtin;      // "sim"; empty for a plugin
  std::string plugin_path;  // the file found (find_driver_plugin)
  std::string where;        // "file:line: key" of the driver: key (messages)
  std::string label() const { return builtin.empty() ? plugin_path : "built-in driver '" + builtin + "'"; }
};

/// A built-in driver of a gateway, registered as a plugin would be.
struct BuiltinDriver {
  const char* name;
  hx_driver_entry_fn entry;
};

/// Loads, checks and creates the driver of `source` on `context` (not yet
/// configured). Throws ConfigError naming the file and the reason.
template <class Kind>
std::unique_ptr<ContainedDriver<typename Kind::Interface>> load_driver(const DriverSource& source,
                                                                       const std::vector<BuiltinDriver>& builtins,
                                                                       typename Kind::Context& context,
                                                                       const char* gateway) {
  try {
    std::shared_ptr<DriverLibrary> library;
    hx_driver_entry_fn entry = nullptr;
    if (source.builtin.empty()) {
      library = DriverLibrary::open(source.plugin_path);
      entry = library->entry();
    } else {
      for (const BuiltinDriver& b : builtins)
        if (source.builtin == b.name) entry = b.entry;
      if (!entry) throw ConfigError("no built-in driver '" + source.builtin + "'");
    }
    const std::string label = source.label();
    const hx_driver_info* info = entry();
    check_driver_info(info, label, Kind::kName, driver_layout<Kind>(), gateway);
    char error[512] = {};
    void* made = info->create(&context, error, sizeof(error));
    if (!made) throw ConfigError(label + ": the driver '" + info->driver_name + "' could not be created: " + error);
    return std::make_unique<ContainedDriver<typename Kind::Interface>>(
        std::move(library), *info, static_cast<typename Kind::Interface*>(made), label);
  } catch (const ConfigError& e) {
    if (source.where.empty()) throw;
    throw ConfigError(source.where + ": " + e.what());
  }
}

/// `driver:` of a gateway file: a built-in's name (`driver: sim`, whose
/// section is the file's top-level `sim:`), or a mapping naming a plugin
/// (`driver: {plugin: libmy_units.so, ...}`, whose section is that mapping:
/// its `plugin` key is the gateway's, every other key the driver's).
/// Fills `source` and returns the section the driver's configure() gets.
/// Throws ConfigError "file:line: key: ..." (unknown built-in, no such plugin).
ConfigNode parse_driver_key(const ConfigNode& driver, const ConfigNode& root, const std::vector<BuiltinDriver>& builtins,
                            DriverSource& source);

}  // namespace hx
