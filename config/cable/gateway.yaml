# Cable gateway (gateway/cable): driver, safety, and the sim driver's
# physical model. Sources of every constant: gateway/cable/include/hx/
# cable_gateway/actuating_unit.h and sim_driver.h.
gateway:
  platform: platform.yaml        # relative to this file
  driver: sim                    # built in (sim: below); a lab's own units: {plugin: libmy_units.so, ...} (docs/drivers.md)
  cycle_rate_hz: 1000            # hx/cable/{platform}/state rate (paper: > 1 kHz)
  clock: realtime                # realtime | lockstep (sim only: waits for each state's answer,
  lockstep_wait_ms: 100          #   at most this long; gateway/cable/README.md)
  safety:                        # Tmin / Tmax come from platform.yaml
    slew_rate_n_per_s: 3000      # full range (1 -> 30 N) in < 10 ms
    command_timeout_ms: 5        # then ramp to Tmin (minimum taut tension)
    safe_ramp_ms: 7              # raised cosine, ~one string/pulley period: no snap (command_guard.h)

sim:
  seed: 1
  cycle_rate_hz: 1000            # one write() = one gateway cycle
  physics_rate_hz: 10000         # integration substeps
  stretch_compensation: true
  motor:                         # brushless DC, paper sec. 5
    rotor_inertia_kg_m2: 2.0e-6  # 20 g cm^2 (paper)
    pulley_inertia_kg_m2: 0.5e-6 # 15 mm aluminium drum, ~8 g (estimate)
    pulley_radius_m: 0.0075      # our choice: 30 N <-> 0.225 N m
    max_force_n: 30.0            # paper
    coulomb_friction_n: 0.10     # bearings + guide pulleys (estimate)
    viscous_friction_n_s_per_m: 0.2
  force_sensor:
    range_n: 125.0               # paper; reads 2 T
    noise_sigma_n: 0.05          # strain gauge + ADC noise (estimate)
  string:
    axial_stiffness_n: 20000     # EA of 0.5 mm UHMWPE line
    axial_damping_n_s: 20.0      # damping * free length (lumped, see actuating_unit.h); < ~3 is unstable
  controller:
    rate_hz: 1000                # inner loop (paper: > 1 kHz)
    velocity_filter_hz: 50       # encoder (62.8 um counts) differentiated at 1 kHz
    acceleration_filter_hz: 10
    hybrid:
      p: 0.8                     # paper sec. 4 (N/N)
      i: 0.3                     # paper (N/N per sample of summed error)
      d: 0.0                     # paper
      integral_limit_n: 1.0      # |I S| bound; larger winds up while a string is slack
      inertia_feedforward_kg: 0.044   # = reflected motor inertia
      viscous_feedforward_n_s_per_m: 0.2
      coulomb_feedforward_n: 0.10
      coulomb_velocity_epsilon_mps: 0.05  # above the velocity estimate's noise
    position_only:
      stiffness_n_per_m: 5000
      damping_n_s_per_m: 20
  hand:                          # the simulated user (sim_driver.h)
    mass_kg: 1.0
    stiffness_n_per_m: 2000
    damping_n_s_per_m: 60
    rotational_inertia_kg_m2: 2.0e-3
    rotational_stiffness_nm_per_rad: 4.0
    rotational_damping_nm_s_per_rad: 0.12
    grasp_mass_kg: 0.05
    grasp_stiffness_n_per_m: 1000
    grasp_damping_n_s_per_m: 10
    trajectory:
      type: bvh
      file: /usr/share/assimp/models/BVH/01_01.bvh   # CMU 01_01, real mocap
      joint: RightHand
      first_frame: 1             # frame 0 of CMU clips is a T-pose reference
      metres_per_unit: 0.05644   # CMU/cgspeed: 1/0.45 inch per unit
      centre_m: [0.0, 0.0, 0.0]
      fit_half_extent_m: [0.2, 0.2, 0.2]
      rotation_scale: 0.5
      grasp_radius_m: 0.085
      smoothing_frames: 9        # 75 ms moving average against marker jitter
