# The frames of the grasp and lift (config/deploy/grasp_lift.yaml, docs/scene.md
# "Grasp"), published by hx_frames. The platform's centre 0.23 m above the
# table top (its hand works 0.15 m below the centre, 8 cm above the table),
# and the glove's hand turned to grasp from the side: palm toward +x
# (wrist -z = world +x), thumb up (wrist -x = world +z), fingers along -y
# (wrist y = world -y): R = Rz(0) Ry(90) Rx(180), its columns
# (0, 0, -1), (0, -1, 0), (-1, 0, 0). The wrist frame is the effector's centre.
transforms:
  - parent: world
    child: platform_a
    position: [0.0, 0.0, 0.23]
    rpy_deg: [0, 0, 0]
  - parent: effector_a
    child: palm_right
    position: [0.0, 0.0, 0.0]
    rpy_deg: [180, 90, 0]
