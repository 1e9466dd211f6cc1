#include "hx/dexmo_gateway/glove_gateway.h"

namespace hx::dexmo_gateway {

GloveGateway::GloveGateway(std::unique_ptr<GloveDriver> driver, const SafetyConfig& safety)
    : driver_(std::move(driver)), safety_(safety) {}

ConfigureResult GloveGateway::configure(std::int64_t now_ns) {
  const DriverStatus activated = driver_->activate(now_ns);
  if (activated != DriverStatus::ok) return {false, std::string("driver: activate failed: ") + hx::to_string(activated)};
  GloveReading reading;
  const DriverStatus read = driver_->read(now_ns, reading);
  if (read != DriverStatus::ok) return {false, std::string("driver: first read failed: ") + hx::to_string(read)};
  std::lock_guard<std::mutex> lock(safety_mutex_);
  output_ = safety_.output(now_ns);
  counters_ = safety_.counters();
  return {true, ""};
}

bool GloveGateway::submit_command(std::int64_t now_ns, const GloveCommand& command) {
  std::lock_guard<std::mutex> lock(safety_mutex_);
  return safety_.submit(now_ns, command);
}

GloveCycleResult GloveGateway::cycle(std::int64_t now_ns, GloveReading& reading) {
  GloveCycleResult result;
  {
    std::lock_guard<std::mutex> lock(safety_mutex_);
    output_ = safety_.output(now_ns);
    counters_ = safety_.counters();
  }
  result.write_status = driver_->write(now_ns, output_);
  result.read_status = driver_->read(now_ns, reading);
  return result;
}

}  // namespace hx::dexmo_gateway
