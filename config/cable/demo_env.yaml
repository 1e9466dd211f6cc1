# Demo scene of the paper's sec. 6 (components/demo_env): cubic frame with
# walls 300 mm apart, graspable cylinder of radius 60 mm. See
# components/demo_env/include/hx/demo_env/demo_environment.h.
frame_centre_m: [0.0, 0.0, 0.0]
frame_half_width_m: [0.150, 0.150, 0.150]
# Wall stiffness: the issue asks for <= 1 mm penetration. With the hand pushing
# 10 N (sim arm 2 kN/m, reference at the wall) the rest depth is
# 10 N / (k + 2 kN/m): 3000 N/m (the former value) gives 2.0 mm, so k >= 8 kN/m
# is needed. Measured over the DDS loop (tests/cable_scenario_test, the sim
# gateway + solver + this node, 1 kHz each, ~3-5 ms round trip): 10 and
# 20 kN/m rest still (x peak-to-peak < 0.06 mm), 40 kN/m oscillates (felt-force
# std 12 N). 15 kN/m: 0.59 mm at 10 N, a factor >= 1.3 (< 2.7) below the
# stability edge.
wall_stiffness_n_per_m: 15000
wall_damping_n_s_per_m: 20
force_limit_n: 30              # the motors' 30 N (paper sec. 5)
cylinder_centre_m: [0.0, 0.0, -0.05]
cylinder_radius_m: 0.060       # paper sec. 6
cylinder_half_height_m: 0.050
cylinder_mass_kg: 0.2
enclose_tolerance_m: 0.002
latch_tolerance_m: 0.001
release_hysteresis_m: 0.005
# Grasp: while the cylinder is held the fingers meet a stop at its radius.
# local (default): the cable gateway's inner loop renders the stop from its own
# encoders (hx/tension/grasp_stop.h), no DDS round trip: 10 kN/m + integral
# holds 59.93-59.95 mm against a ~20 N squeeze (gateway/cable/test/
# grasp_stop_loop_test; 30 kN/m without integral oscillates +-1 mm at the 1 kHz
# inner rate). remote: the grasp force k max(R - r, 0) + k_i I - d r' is
# computed here for each effector estimate and crosses the process loop: with
# the event-driven loop a spring alone holds only 5 kN/m stably (56.6 mm at
# that squeeze; 10 kN/m oscillates +-3 mm); with the remote integral, 2 kN/m +
# k_i 2e4 or 5 kN/m + k_i 5e4 hold 59.91-59.96 mm (bench/grasp_remote.sh).
grasp_rendering: local
grasp_stiffness_n_per_m: 10000
grasp_damping_n_s_per_m: 30
grasp_integral_n_per_m_s: 200000   # local rendering
grasp_remote_integral_n_per_m_s: 0 # remote rendering (e.g. 20000 with grasp_stiffness_n_per_m: 2000)
grasp_force_limit_n: 30
