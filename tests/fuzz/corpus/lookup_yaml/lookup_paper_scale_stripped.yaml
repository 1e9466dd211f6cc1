samples: 128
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
side: right
command_rate_hz: 30
max_answer_age_frames: 3
pose_timeout_ms: 200
use_platform_pose: false
fixed_hand_pose:
  position: [-0.03, -0.07, 0.042]
  rpy_deg: [0, 0, 0]
