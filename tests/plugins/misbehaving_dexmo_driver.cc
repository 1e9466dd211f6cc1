// A glove driver plugin that misbehaves as its section says (misbehaviour.h);
// otherwise a glove whose fingers stay open and report the command applied.
#include "hx/dexmo_gateway/driver_plugin.h"
#include "misbehaviour.h"

namespace {

namespace gw = hx::dexmo_gateway;

class MisbehavingGlove final : public gw::GloveDriver {
 public:
  explicit MisbehavingGlove(gw::GloveDriverContext&) {}
  hx::ConfigureResult configure(const hx::ConfigNode& section) override { return misbehaviour_.configure(section); }
  hx::DriverStatus activate(std::int64_t) override { return misbehaviour_.activate(); }
  hx::DriverStatus read(std::int64_t now_ns, gw::GloveReading& reading) override {
    const hx::DriverStatus status = misbehaviour_.read();
    reading = gw::GloveReading{};
    reading.stamp_ns = now_ns;
    for (int f = 0; f < gw::kFingerCount; ++f) {
      reading.applied_target[static_cast<std::size_t>(f)] = applied_.fingers[static_cast<std::size_t>(f)].target_bend;
      reading.applied_stiffness[static_cast<std::size_t>(f)] = applied_.fingers[static_cast<std::size_t>(f)].stiffness;
    }
    return status;
  }
  hx::DriverStatus write(std::int64_t, const gw::GloveCommand& command) override {
    const hx::DriverStatus status = misbehaviour_.write();
    applied_ = command;
    return status;
  }
  hx::DriverStatus deactivate(std::int64_t) override {
    misbehaviour_.deactivated();
    applied_ = gw::GloveCommand{};
    return hx::DriverStatus::ok;
  }

 private:
  hx::test::Misbehaviour misbehaviour_;
  gw::GloveCommand applied_;
};

}  // namespace

HX_DEXMO_DRIVER_PLUGIN(MisbehavingGlove, "misbehaving_glove")
