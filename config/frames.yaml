# The lab's static frame tree (docs/frames.md), published by hx_frames on
# hx/frames/static (latched): the one place these transforms are set. The
# scene service, the lookup service, the CLI (hx frames) and viewers read them
# from the topic and apply them the same way.
#
# A branch per device (docs/frames.md): platform_<p> and effector_<p> of the
# platform p (its effector_<p> in platform_<p> is the moving
# platform_from_effector of hx/cable/<p>/effector), palm_<g> of the glove g.
# This lab: the platform "a" and the glove "right" mounted on its effector.
#
# Each transform is parent_from_child: position (m) and rpy_deg (roll, pitch,
# yaw: R = Rz(yaw) Ry(pitch) Rx(roll)) of the child frame's origin and axes in
# the parent's.
transforms:
  # The string platform's frame (origin at the frame centre) in the scene's
  # world (z up): its centre 0.25 m above the book on the table.
  - parent: world
    child: platform_a
    position: [0.0, 0.0, 0.25]
    rpy_deg: [0, 0, 0]
  # The glove's mount on the exoskeleton: the hand model's root (the wrist
  # frame of config/hand/right.yaml) in the effector's frame. Measure it on
  # your mount. Here the effector's centre (the scene's 4 cm contact sphere)
  # is the middle of the palm: 4 cm distal of the wrist frame (its y, toward
  # the fingers) and 2 cm palmar of it, palm down (wrist x = effector x,
  # z dorsal = effector z). The wrist frame in the effector's is then:
  - parent: effector_a
    child: palm_right
    position: [0.0, -0.04, 0.02]
    rpy_deg: [0, 0, 0]
