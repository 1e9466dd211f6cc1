# Right-hand kinematic model in Denavit–Hartenberg parameters from the wrist.
# (A left hand is this model mirrored by -1 in x: hx::hand::mirrored(), not a file.)
#
# Wrist frame: x ulnar (toward the little finger), y distal, z dorsal.
# Each DH row: frame_{j+1} = frame_j * Rz(theta_offset + q) * Tz(d) * Tx(a) * Rx(alpha).
# Lengths are ratios of the hand length (wrist crease to middle fingertip);
# this file scales by hand_length_m.
#
# Sources
#  - Segment lengths (a_ratio): Buchholz B., Armstrong T.J., Goldstein S.A.,
#    "Anthropometric data for describing the kinematics of the human hand",
#    Ergonomics 35(3):261-273, 1992 — segment length as a proportion of hand
#    length (thumb metacarpal 0.251, proximal 0.196, distal 0.158; index
#    0.374/0.265/0.143/0.097; middle 0.373/0.277/0.170/0.108; ring
#    0.336/0.259/0.165/0.107; little 0.295/0.206/0.117/0.093).
#  - Joint ranges (range_deg): Kapandji I.A., "The Physiology of the Joints,
#    Vol. 1: Upper Limb" (MCP flexion ~90°, PIP 100-110°, DIP 80-90°, thumb MCP
#    ~60°, IP ~80°); Hume M.C. et al., "Functional range of motion of the
#    joints of the hand", J. Hand Surg. 15A(2):240-243, 1990.
#  - Power-grasp coupling (driven_deg: q at bend 0 and bend 1; every driven
#    joint linear in the bar rotation, seed 000 section IV): DIP = 2/3 PIP
#    (Rijpkema H., Girard M., "Computer animation of knowledge-based human
#    grasping", SIGGRAPH 1991); PIP/MCP ≈ 1.18 is an ASSUMED coefficient in the
#    spirit of Kamper D.G., Cruz E.G., Siegel M.P., "Stereotypical fingertip
#    trajectories during grasp", J. Neurophysiol. 90:3702-3710, 2003 — it is
#    not a number taken from the seed (whose refs [29]-[31] give no values).
#  - CMC projections (wrist_from_base): no model exists (seed 000 section IV-A);
#    these are exemplary values placing the MCP heads on a transverse arch at
#    metacarpal-length distance from the carpus, the thumb CMC radial/palmar.
#    Palm hollowing joints are not modelled.
#
# Sensed joints map a normalised glove reading 0..1 linearly onto range_deg.
side: right
hand_length_m: 0.19
fingers:
  thumb:
    wrist_from_base: {xyz_ratio: [-0.132, 0.105, -0.053], rpy_deg: [-120.0, 20.0, 140.0]}
    joints:
      - {name: cmc_abduction, sensed: abduction, a_ratio: 0.0, alpha_deg: -90.0, range_deg: [-15.0, 30.0]}
      - {name: cmc_flex, sensed: thumb_cmc_flex, a_ratio: 0.251, alpha_deg: 90.0, range_deg: [-10.0, 40.0]}
      - {name: mcp_flex, driven_deg: [0.0, 50.0], a_ratio: 0.196, range_deg: [-10.0, 60.0]}
      - {name: ip_flex, driven_deg: [0.0, 65.0], a_ratio: 0.158, range_deg: [-15.0, 80.0]}
  index:
    wrist_from_base: {xyz_ratio: [-0.116, 0.395, 0.0], rpy_deg: [0.0, 0.0, 95.0]}
    joints:
      - {name: mcp_abduction, sensed: abduction, a_ratio: 0.0, alpha_deg: -90.0, range_deg: [-15.0, 15.0]}
      - {name: mcp_flex, driven_deg: [0.0, 85.0], a_ratio: 0.265, range_deg: [-20.0, 90.0]}
      - {name: pip_flex, driven_deg: [0.0, 100.0], a_ratio: 0.143, range_deg: [0.0, 110.0]}
      - {name: dip_flex, driven_deg: [0.0, 66.7], a_ratio: 0.097, range_deg: [-5.0, 90.0]}
  middle:
    wrist_from_base: {xyz_ratio: [-0.016, 0.405, 0.0], rpy_deg: [0.0, 0.0, 90.0]}
    joints:
      - {name: mcp_abduction, sensed: abduction, a_ratio: 0.0, alpha_deg: -90.0, range_deg: [-15.0, 15.0]}
      - {name: mcp_flex, driven_deg: [0.0, 85.0], a_ratio: 0.277, range_deg: [-20.0, 90.0]}
      - {name: pip_flex, driven_deg: [0.0, 100.0], a_ratio: 0.170, range_deg: [0.0, 110.0]}
      - {name: dip_flex, driven_deg: [0.0, 66.7], a_ratio: 0.108, range_deg: [-5.0, 90.0]}
  ring:
    wrist_from_base: {xyz_ratio: [0.079, 0.379, 0.0], rpy_deg: [0.0, 0.0, 85.0]}
    joints:
      - {name: mcp_abduction, sensed: abduction, a_ratio: 0.0, alpha_deg: -90.0, range_deg: [-15.0, 15.0]}
      - {name: mcp_flex, driven_deg: [0.0, 85.0], a_ratio: 0.259, range_deg: [-20.0, 90.0]}
      - {name: pip_flex, driven_deg: [0.0, 100.0], a_ratio: 0.165, range_deg: [0.0, 110.0]}
      - {name: dip_flex, driven_deg: [0.0, 66.7], a_ratio: 0.107, range_deg: [-5.0, 90.0]}
  little:
    wrist_from_base: {xyz_ratio: [0.163, 0.337, 0.0], rpy_deg: [0.0, 0.0, 80.0]}
    joints:
      - {name: mcp_abduction, sensed: abduction, a_ratio: 0.0, alpha_deg: -90.0, range_deg: [-20.0, 20.0]}
      - {name: mcp_flex, driven_deg: [0.0, 85.0], a_ratio: 0.206, range_deg: [-20.0, 90.0]}
      - {name: pip_flex, driven_deg: [0.0, 100.0], a_ratio: 0.117, range_deg: [0.0, 110.0]}
      - {name: dip_flex, driven_deg: [0.0, 66.7], a_ratio: 0.093, range_deg: [-5.0, 90.0]}
