gateway:
  platform: platform.yaml
  driver: sim
  cycle_rate_hz: 1000
  safety:
    slew_rate_n_per_s: 3000
    command_timeout_ms: 5
    safe_ramp_ms: 7
sim:
  seed: 1
  cycle_rate_hz: 1000
  physics_rate_hz: 10000
  stretch_compensation: true
  motor:
    rotor_inertia_kg_m2: 2.0e-6
    pulley_inertia_kg_m2: 0.5e-6
    pulley_radius_m: 0.0075
    max_force_n: 30.0
    coulomb_friction_n: 0.10
    viscous_friction_n_s_per_m: 0.2
  force_sensor:
    range_n: 125.0
    noise_sigma_n: 0.05
  string:
    axial_stiffness_n: 20000
    axial_damping_n_s: 20.0
  controller:
    rate_hz: 1000
    velocity_filter_hz: 50
    acceleration_filter_hz: 10
    hybrid:
      p: 0.8
      i: 0.3
      d: 0.0
      integral_limit_n: 1.0
      inertia_feedforward_kg: 0.044
      viscous_feedforward_n_s_per_m: 0.2
      coulomb_feedforward_n: 0.10
      coulomb_velocity_epsilon_mps: 0.05
    position_only:
      stiffness_n_per_m: 5000
      damping_n_s_per_m: 20
  hand:
    mass_kg: 1.0
    stiffness_n_per_m: 2000
    damping_n_s_per_m: 60
    rotational_inertia_kg_m2: 2.0e-3
    rotational_stiffness_nm_per_rad: 4.0
    rotational_damping_nm_s_per_rad: 0.12
    grasp_mass_kg: 0.05
    grasp_stiffness_n_per_m: 1000
    grasp_damping_n_s_per_m: 10
    trajectory: {type: grasp_closing, position_m: [0.0000, 0.0000, -0.0500], grasp_radius_m: 0.085, closed_radius_m: 0.040, rate_mps: 0.05, start_s: 1.50, move_m: [0.0400, 0.0000, 0.0300], move_speed_mps: 0.050, move_start_s: 4.00}
