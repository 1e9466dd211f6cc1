// Checks a gateway's judgement of its driver (hx/core/driver_health.h) and
// the plugin interface's checks (hx/core/driver_plugin.h) without loading a
// library: a fault is an exception, a hardware_error or N consecutive
// overruns (one stalled cycle is counted, not a fault), and sticks; the
// budget's defaults and its file section; an entry of another version,
// kind, ABI or layout is refused with a message naming it; `driver:` is a
// built-in's name or a plugin mapping; ContainedDriver turns a throw into
// hardware_error, counted with its message.
#include <gtest/gtest.h>

#include <stdexcept>

#include "hx/core/driver_health.h"
#include "hx/core/driver_plugin.h"

namespace hx {
namespace {

constexpr DriverStatus kOk = DriverStatus::ok;

TEST(DriverHealth, AHealthyDriverNeverFaultsAndItsSlowestCycleIsKept) {
  DriverHealth health({500'000, 3});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 1000 + i), DriverFault::none);
  EXPECT_EQ(health.counters().max_cycle_ns, 1099u);
  EXPECT_EQ(health.counters().overruns, 0u);
}

TEST(DriverHealth, AnExceptionOrAHardwareErrorFaultsAtOnceAndTheFaultSticks) {
  DriverHealth thrown({500'000, 3});
  EXPECT_EQ(thrown.on_cycle(kOk, kOk, 0, 10), DriverFault::none);
  EXPECT_EQ(thrown.on_cycle(DriverStatus::hardware_error, kOk, 1, 10), DriverFault::exception);
  EXPECT_EQ(thrown.counters().exceptions, 1u);
  EXPECT_EQ(thrown.on_cycle(kOk, kOk, 1, 10), DriverFault::exception);  // sticky
  DriverHealth failed({500'000, 3});
  EXPECT_EQ(failed.on_cycle(kOk, DriverStatus::hardware_error, 0, 10), DriverFault::hardware_error);
  EXPECT_EQ(failed.counters().hardware_errors, 1u);
  // invalid_command is the guard's business (counted by the gateway), not a fault.
  DriverHealth invalid({500'000, 3});
  EXPECT_EQ(invalid.on_cycle(kOk, DriverStatus::invalid_command, 0, 10), DriverFault::none);
  // Outside the cycle (activate).
  DriverHealth activate({500'000, 3});
  EXPECT_EQ(activate.on_call(DriverStatus::hardware_error, 0), DriverFault::hardware_error);
}

TEST(DriverHealth, OnlyConsecutiveOverrunsFaultTheDriver) {
  DriverHealth health({500'000, 3});
  // Stalled cycles between good ones: counted, never a fault.
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 2'000'000), DriverFault::none);
    EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 2'000'000), DriverFault::none);
    EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 100'000), DriverFault::none);
  }
  EXPECT_EQ(health.counters().overruns, 20u);
  EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 500'000), DriverFault::none);  // at the budget: not over it
  EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 500'001), DriverFault::none);
  EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 500'001), DriverFault::none);
  EXPECT_EQ(health.on_cycle(kOk, kOk, 0, 500'001), DriverFault::overrun);
  EXPECT_EQ(health.counters().max_cycle_ns, 2'000'000u);
}

TEST(DriverBudget, DefaultsToHalfThePeriodAndReadsItsSection) {
  EXPECT_EQ(load_driver_budget(nullptr, 1000.0).cycle_ns, 500'000);
  EXPECT_EQ(load_driver_budget(nullptr, 100.0).cycle_ns, 5'000'000);
  EXPECT_EQ(load_driver_budget(nullptr, 100.0).overruns_to_fault, 10);
  const ConfigNode section = parse_config("cycle_us: 250\noverruns_to_fault: 4\n", "g.yaml");
  const DriverBudget budget = load_driver_budget(&section, 1000.0);
  EXPECT_EQ(budget.cycle_ns, 250'000);
  EXPECT_EQ(budget.overruns_to_fault, 4);
  const ConfigNode typo = parse_config("cycle_ms: 1\n", "g.yaml");
  EXPECT_THROW(load_driver_budget(&typo, 1000.0), ConfigError);
}

// A device kind of the tests' own.
struct TestReading {
  double value = 0.0;
};
struct TestCommand {
  double value = 0.0;
};
struct TestTruth {};
using TestDriver = DeviceDriver<TestReading, TestCommand, TestTruth>;
struct TestContext {
  int throws_in_read = 0;
};
struct TestKind {
  using Interface = TestDriver;
  using Context = TestContext;
  static constexpr const char* kName = "test";
};

class Thrower final : public TestDriver {
 public:
  explicit Thrower(TestContext& context) : throws_(context.throws_in_read != 0) {}
  ConfigureResult configure(const ConfigNode&) override { throw std::runtime_error("no such port"); }
  DriverStatus activate(std::int64_t) override { return DriverStatus::ok; }
  DriverStatus read(std::int64_t, TestReading&) override {
    if (throws_) throw std::runtime_error("link lost");
    return DriverStatus::ok;
  }
  DriverStatus write(std::int64_t, const TestCommand&) override { return DriverStatus::ok; }
  DriverStatus deactivate(std::int64_t) override { return DriverStatus::ok; }

 private:
  bool throws_;
};

const hx_driver_info* thrower_entry() { return driver_info<TestKind, Thrower>("thrower"); }

std::string refusal(const hx_driver_info& info) {
  try {
    check_driver_info(&info, "libx.so", TestKind::kName, driver_layout<TestKind>(), "hx_test_gateway");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DriverInfo, AnEntryOfAnotherVersionKindAbiOrLayoutIsRefusedNamingIt) {
  const hx_driver_info good = *thrower_entry();
  EXPECT_EQ(refusal(good), "");
  hx_driver_info version = good;
  version.interface_version = 7;
  EXPECT_EQ(refusal(version),
            "libx.so: built for driver interface version 7, but this hx_test_gateway has version 1: rebuild the "
            "plugin against this hx");
  hx_driver_info kind = good;
  kind.device_kind = "cable";
  EXPECT_EQ(refusal(kind), "libx.so: driver 'thrower' is a cable driver; hx_test_gateway drives test devices");
  hx_driver_info abi = good;
  abi.cxx_abi = "libc++";
  EXPECT_NE(refusal(abi).find("libx.so: built with the C++ library 'libc++'"), std::string::npos);
  hx_driver_info layout = good;
  layout.layout.command_size += 8;
  EXPECT_EQ(refusal(layout), "libx.so: its test Command size is 16 bytes, this gateway's 8: built against other hx "
                             "headers; rebuild it against this hx");
}

TEST(DriverKey, NamesABuiltInWithItsTopLevelSectionOrAPluginWithItsMapping) {
  const std::vector<BuiltinDriver> builtins = {{"sim", &thrower_entry}};
  const ConfigNode root = parse_config("driver: sim\nsim: {a: 1}\n", "g.yaml");
  DriverSource source;
  const ConfigNode section = parse_driver_key(root.child("driver"), root, builtins, source);
  EXPECT_EQ(source.builtin, "sim");
  EXPECT_EQ(section.get<int>("a"), 1);
  EXPECT_EQ(source.label(), "built-in driver 'sim'");
  EXPECT_EQ(source.where, "g.yaml:1: driver");
  const ConfigNode plugin = parse_config("driver: {plugin: lib/libx.so, port: ttyS0}\n", "conf/g.yaml");
  const ConfigNode mapping = parse_driver_key(plugin.child("driver"), plugin, builtins, source);
  EXPECT_EQ(source.plugin_path, "conf/lib/libx.so");  // relative to the gateway file
  EXPECT_EQ(mapping.get<std::string>("port"), "ttyS0");
  try {
    parse_driver_key(parse_config("driver: usb\n", "g.yaml").child("driver"), root, builtins, source);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("g.yaml:1: driver: unknown driver 'usb' (built in: sim;"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parse_driver_key(parse_config("driver: {plugin: libnone.so}\n", "g.yaml").child("driver"), root,
                                builtins, source),
               ConfigError);
}

TEST(ContainedDriver, AThrowIsHardwareErrorCountedWithItsMessage) {
  TestContext context{1};
  DriverSource source;
  source.builtin = "thrower";
  auto driver = load_driver<TestKind>(source, {{"thrower", &thrower_entry}}, context, "hx_test_gateway");
  const ConfigureResult configured = driver->configure(parse_config("{}", "g.yaml"));
  EXPECT_FALSE(configured.ok);
  EXPECT_EQ(configured.message, "configure threw: no such port");
  TestReading reading;
  EXPECT_EQ(driver->read(0, reading), DriverStatus::hardware_error);
  EXPECT_EQ(driver->exceptions().count, 2u);
  EXPECT_STREQ(driver->exceptions().last, "link lost");
  EXPECT_EQ(driver->write(0, TestCommand{}), DriverStatus::ok);
  EXPECT_FALSE(driver->simulated());
}

}  // namespace
}  // namespace hx
