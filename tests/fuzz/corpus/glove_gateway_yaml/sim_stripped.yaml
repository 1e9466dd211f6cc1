driver: sim
side: right
loop_rate_hz: 100
safety:
  command_timeout_ms: 100
  max_stiffness: 1.5
sim:
  physics_step_us: 1000
  command_rate_hz: 30
  sensor_bits: 12
  sensor_noise: 0.0
  seed: 1
  bar_range_deg: 90
  inertia_kg_m2: 2.0e-4
  damping_nm_s_per_rad: 0.05
  initial_bend: 0.0
  abduction: [0.5, 0.5, 0.5, 0.5, 0.5]
  thumb_cmc_flex: 0.5
  user:
    goal_bend: 1.0
    max_torque_nm: 0.15
    gain_nm_per_rad: 0.5
