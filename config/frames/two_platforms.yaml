# The frame tree of config/deploy/two_platforms.yaml (docs/frames.md): a
# branch per platform. Each transform is parent_from_child: position (m) and
# rpy_deg (R = Rz(yaw) Ry(pitch) Rx(roll)).
transforms:
  # Platform a's frame (origin at its frame centre) 0.25 m above the
  # paper-scale book, as in config/frames.yaml.
  - parent: world
    child: platform_a
    position: [0.0, 0.0, 0.25]
    rpy_deg: [0, 0, 0]
  # Platform b's: the second person's, 0.4 m to +x over the same table.
  - parent: world
    child: platform_b
    position: [0.4, 0.0, 0.25]
    rpy_deg: [0, 0, 0]
