# The simulated user of config/deploy/glove_on_platform.yaml (hx_cable_gateway
# --trajectory): the hand starts 8 cm above the paper-scale scene's book
# (platform frame: config/frames.yaml puts the platform's centre 0.25 m above
# it) and lowers at 2 cm/s from t = 2 s until the effector sphere (4 cm)
# would reach 1 mm into the book; the scene's god object holds it on the
# surface, and the glove wearer (hx_dexmo_gateway --hand-from-platform: one
# simulated person) closes the fingers once the hand rests there.
type: grasp_closing
position_m: [-0.03, -0.07, -0.17]
grasp_radius_m: 0.085
closed_radius_m: 0.085          # the grasp DOF stays open: the glove closes the fingers
rate_mps: 0.0
move_m: [0.0, 0.0, -0.041]
move_speed_mps: 0.02
move_start_s: 2.0
