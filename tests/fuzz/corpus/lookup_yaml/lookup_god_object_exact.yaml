samples: 8
joint_angle_attributes: false
mode: god_object
refinement: exact
refine_iterations: 6
god_object_contact_margin_m: 0.0
materials:
  - {id: 0, name: default, stiffness: 1.0}
  - {id: 1, name: soft, stiffness: 0.3}
  - {id: 2, name: rigid, stiffness: 1.5}
hand_model: ../hand/right.yaml
side: right
command_rate_hz: 30
max_answer_age_frames: 3
pose_timeout_ms: 200
fixed_hand_pose:
  position: [0.0, 0.0, 0.15]
  rpy_deg: [0, 0, 0]
