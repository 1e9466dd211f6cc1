# A cable gateway file for the example driver. The platform's file is the
# installed one (share/hx/config/cable/platform.yaml of the prefix hx is in);
# write its path here, or copy it beside this file.
gateway:
  platform: platform.yaml
  driver:
    plugin: ./build-driver/libexample_units.so   # relative to this file; a bare name: <prefix>/lib/hx/drivers
    watchdog_ms: 20                              # the units' own watchdog (example_units.cc)
    unit_time_constant_ms: 3
  cycle_rate_hz: 1000
  driver_budget:
    cycle_us: 500                                # read + write together (hx/core/driver_health.h)
    overruns_to_fault: 10
  safety:
    slew_rate_n_per_s: 3000
    command_timeout_ms: 5
    safe_ramp_ms: 7
