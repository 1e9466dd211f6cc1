# The simulated user of config/deploy/two_people.yaml (hx_cable_gateway
# --trajectory), the wall push of tests/cable_scenario_test.cc: the hand at
# the platform's centre, its radius at the 85 mm stop, moves along +x at
# 0.1 m/s from x = -0.05 m until its sphere touches the +x wall of the demo
# scene (config/cable/demo_env.yaml: walls 0.15 m from the centre, so the
# centre at 0.15 - 0.085 = 0.065 m, reached 1.15 s after the gateway starts)
# and then pushes 10 N into it (the arm's reference stops at the wall).
type: wall_push
position_m: [-0.05, 0, 0]
grasp_radius_m: 0.085
wall_x_m: 0.065
speed_mps: 0.1
push_force_n: 10.0
overshoot_m: 0
