# Dexmo gateway with the built-in simulated glove (gateway/dexmo).
driver: sim                   # built in (sim: below); a glove's own: {plugin: libmy_glove.so, ...} (docs/drivers.md)
side: right
loop_rate_hz: 100             # the glove's rate: gateway loop = sim sensor rate (reads, state, writes); the
                              #   lookup answers each state, so commands come at this rate too
safety:
  command_timeout_ms: 100     # no command for longer -> every stiffness 0
  max_stiffness: 1.5          # a_max (seed 000: fits valid over 0..1.5)
sim:
  physics_step_us: 1000
  command_rate_hz: 100        # commands latched once per device period (loop_rate_hz); 30: Dexta's advice to
                              #   the paper (seed 000 VII-C), each command then held three periods
  sensor_bits: 12             # normalised readings quantized to 12 bit
  sensor_noise: 0.0
  seed: 1
  bar_range_deg: 90           # bar rotation for bend 0 -> 1
  inertia_kg_m2: 2.0e-4       # finger + exoskeleton link about the MCP
  damping_nm_s_per_rad: 0.05   # terminal speed τ_user/b = 3 rad/s: a ~0.5 s closing
  initial_bend: 0.0
  abduction: [0.5, 0.5, 0.5, 0.5, 0.5]
  thumb_cmc_flex: 0.5
  user:                       # the simulated wearer closes the hand
    goal_bend: 1.0
    max_torque_nm: 0.15       # bounded effort: < τ(1.0) = 0.344 N·m, so a = 1 stops the finger
    gain_nm_per_rad: 0.5
