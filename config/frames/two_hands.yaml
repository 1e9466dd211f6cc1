# The frame tree of config/deploy/two_hands.yaml (docs/frames.md). Neither
# glove is on a platform: each lookup service places its hand by its
# fixed_hand_pose (config/glove/lookup_paper_scale.yaml for right,
# lookup_paper_scale_left.yaml for left), so there is no palm_right or
# palm_left here. The scene service also serves its default platform "a"
# (its --platforms is never empty): platform_a where config/frames.yaml has it.
transforms:
  - parent: world
    child: platform_a
    position: [0.0, 0.0, 0.25]
    rpy_deg: [0, 0, 0]
