# The demo environment with hx_world's movable boxes (hx_demo_environment
# --world, docs/scene.md "Coupling"): the walls 1 m from the centre and the
# cylinder 5 m below, both out of the hand's reach, so that the hand meets
# only the world's boxes (config/scenes/push.yaml).
frame_centre_m: [0.0, 0.0, 0.0]
frame_half_width_m: [1.0, 1.0, 1.0]
wall_stiffness_n_per_m: 15000
wall_damping_n_s_per_m: 20
force_limit_n: 30
cylinder_centre_m: [0.0, 0.0, -5.0]
# The hand-box virtual coupling: k_o = 3 kN/m, b_o = 20 N s/m > k_o (T/2 +
# delay) = 3000 (0.0005 + 0.005) = 16.5 N s/m (docs/scene.md, "Coupling").
object_stiffness_n_per_m: 3000
object_damping_n_s_per_m: 20
# Friction of the hand on a box, stick-slip (a bar carried on two open hands
# slides and rolls off frictionless ones): a tangential spring of 1 kN/m to
# where the hand stuck and a damper of 20 N s/m, at most 0.8 N per newton of
# normal force (skin on wood), past which it slips. Passive through the
# loop's delay as the normal coupling: 20 > 1000 (0.0005 + 0.005) = 5.5.
object_friction: 0.8
object_friction_stiffness_n_per_m: 1000
object_friction_damping_n_s_per_m: 20
