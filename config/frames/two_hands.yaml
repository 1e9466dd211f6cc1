# The frame tree of config/deploy/two_hands.yaml (docs/frames.md). Neither
# glove is on a platform: each lookup service places its hand by its
# fixed_hand_pose (config/glove/lookup_paper_scale*.yaml), so the tree holds
# only the world's platform frame, as config/frames.yaml.
transforms:
  - parent: world
    child: platform_a
    position: [0.0, 0.0, 0.25]
    rpy_deg: [0, 0, 0]
