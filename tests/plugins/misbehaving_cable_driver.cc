// A cable driver plugin that misbehaves as its section says (misbehaviour.h);
// otherwise units that hold the hand still and apply the commanded tensions.
// Built also as a plugin of another interface version
// (HX_TEST_WRONG_VERSION) and as a shared object without an entry point
// (HX_TEST_NO_ENTRY).
#include "hx/cable_gateway/driver_plugin.h"
#include "misbehaviour.h"

namespace {

namespace gw = hx::cable_gateway;

class MisbehavingUnits final : public gw::CableDriver {
 public:
  explicit MisbehavingUnits(gw::CableDriverContext& context) : platform_(*context.platform) {
    hx::tension::EffectorPose pose;
    pose.grasp_radius_m = 0.5 * (platform_.geometry.grasp_radius_min_m + platform_.geometry.grasp_radius_max_m);
    lengths_ = hx::tension::string_lengths(platform_.geometry, pose);
    tensions_.fill(platform_.geometry.tension_min_n);
  }
  hx::ConfigureResult configure(const hx::ConfigNode& section) override { return misbehaviour_.configure(section); }
  hx::DriverStatus activate(std::int64_t) override { return misbehaviour_.activate(); }
  hx::DriverStatus read(std::int64_t now_ns, gw::CableReading& reading) override {
    const hx::DriverStatus status = misbehaviour_.read();
    reading.stamp_ns = now_ns;
    reading.lengths_m = lengths_;
    reading.tensions_n = tensions_;
    reading.commanded_tensions_n = tensions_;
    reading.unit_status.fill(gw::UnitStatus::ok);
    reading.grasp_stop_force_n = 0.0;
    return status;
  }
  hx::DriverStatus write(std::int64_t, const gw::CableSetpoint& setpoint) override {
    const hx::DriverStatus status = misbehaviour_.write();
    tensions_ = setpoint.tensions_n;
    return status;
  }
  hx::DriverStatus deactivate(std::int64_t) override {
    misbehaviour_.deactivated();
    tensions_.fill(platform_.geometry.tension_min_n);
    return hx::DriverStatus::ok;
  }

 private:
  gw::Platform platform_;
  hx::test::Misbehaviour misbehaviour_;
  gw::StringArray lengths_{}, tensions_{};
};

}  // namespace

#if defined(HX_TEST_WRONG_VERSION)
// The entry point of a plugin built for another interface version: its
// first member says so (the rest of its layout is not this version's).
extern "C" __attribute__((visibility("default"))) const hx_driver_info* hx_driver_entry(void) {
  static hx_driver_info info = *hx::driver_info<gw::CableDriverKind, MisbehavingUnits>("misbehaving");
  info.interface_version = 999;
  return &info;
}
#elif !defined(HX_TEST_NO_ENTRY)
HX_CABLE_DRIVER_PLUGIN(MisbehavingUnits, "misbehaving")
#else
// No entry point: keeps the class in the library all the same.
extern "C" __attribute__((visibility("default"))) void* hx_test_not_an_entry(gw::CableDriverContext* context) {
  return new MisbehavingUnits(*context);
}
#endif
