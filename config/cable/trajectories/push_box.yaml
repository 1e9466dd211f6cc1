# The simulated user of the push scenario (tests/world_push_test.cc,
# docs/scene.md "Movable objects"): the open hand, its sphere at the 85 mm
# stop of the grasp DOF (as the wall push: an opening grasp would widen the
# sphere into the box, and the contact's force opens the grasp), at the
# height of config/scenes/push.yaml's box centre (z = -0.05 m; platform
# frame = the demo environment's world), 35 mm short of touching the box's
# -x face (x = -0.06 m); from t = 0.5 s it moves 0.2 m along +x at a
# constant 0.1 m/s, touching at t = 0.85 s and pushing the box across the
# table until t = 2.5 s.
type: grasp_closing
position_m: [-0.18, 0.0, -0.05]
grasp_radius_m: 0.085
closed_radius_m: 0.085
rate_mps: 0.0
move_m: [0.2, 0.0, 0.0]
move_speed_mps: 0.1
move_start_s: 0.5
