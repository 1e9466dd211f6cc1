samples: 16
joint_angle_attributes: false
mode: intersection
refinement: none
refine_iterations: 6
god_object_contact_margin_m: 0.0
materials:
  - {id: 0, name: default, stiffness: 1.0}
  - {id: 1, name: soft, stiffness: 0.3}
  - {id: 2, name: rigid, stiffness: 1.5}
hand_model: ../hand/right.yaml
side: left
command_rate_hz: 30
max_answer_age_frames: 3
pose_timeout_ms: 200
fixed_hand_pose:
  position: [0.0, 0.0, 0.15]
  rpy_deg: [0, 0, 0]
#---- hand model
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
