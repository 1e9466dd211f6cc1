# The simulated person of the grasp and lift (config/deploy/grasp_lift.yaml,
# docs/scene.md "Grasp"), in the platform's frame (config/frames/grasp_lift.yaml
# puts its centre 0.23 m above the table): the hand waits 6 cm short of the
# cylinder for 2 s (the glove's gateway sees it before it moves: its wearer
# measures the reach from there), moves in along +x at 10 cm/s (2.0-2.6 s)
# and rests there; the wearer (hx_dexmo_gateway --hand-from-platform) closes
# the fingers 0.3 s later, around the cylinder; from 4.1 s the hand lifts it
# 8 cm at 8 cm/s and holds it up; the wearer opens the hand 1.5 s after the lift
# (--release-after-carry-mm 30), and the cylinder falls back on the table.
type: waypoints
grasp_radius_m: 0.085
waypoints:
  - {t_s: 2.0, position_m: [-0.06, 0.0, -0.15]}
  - {t_s: 2.6, position_m: [0.0, 0.0, -0.15]}
  - {t_s: 4.1, position_m: [0.0, 0.0, -0.15]}
  - {t_s: 5.1, position_m: [0.0, 0.0, -0.07]}
