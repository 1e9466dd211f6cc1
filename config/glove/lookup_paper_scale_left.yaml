# The LEFT hand's lookup service over the paper-scale scene, for two hands on
# one book (config/deploy/two_hands.yaml): as lookup_paper_scale.yaml (the
# right hand's), with side: left (the hand model mirrored in x) and the
# fixed hand pose beside the right hand's, 8 cm to its +x on the book (the
# little fingers 18 mm apart).
# Lookup service (components/lookup): sampled forward model and F⁻¹.
samples: 128                    # vertices per finger curve, β uniform in [0, 1]
joint_angle_attributes: false   # also store every driven joint angle per vertex
mode: intersection              # intersection | god_object (seed 000 VII-A: intersection is more stable)
refinement: none                # none | exact (re-evaluate F inside the hit segment)
refine_iterations: 6
god_object_contact_margin_m: 0.0
materials:                      # id -> stiffness a in [0, 1.5]
  - {id: 0, name: default, stiffness: 1.0}
  - {id: 1, name: soft, stiffness: 0.3}
  - {id: 2, name: rigid, stiffness: 1.5}
# Service node (hx_lookup_service, components/lookup/node):
hand_model: ../hand/right.yaml  # relative to this file
side: left                      # right | left (left = right mirrored in x); hx launch gives --side too
command_rate_hz: 0              # 0: a frame and a command per glove state, at the glove's rate (its gateway's
                                #   loop_rate_hz: 100 Hz for the sim), each held one device period; 30: the paper's limit (VII-C)
max_answer_age_frames: 3        # curve hits older than this many frames: stiffness 0
answer_timeout_ms: 16.7         # no hits for the newest frame this long after it: a command with stiffness 0
pose_timeout_ms: 200            # no valid platform pose (hx/cable/{platform}/effector + hx/frames/static) for longer -> fixed_hand_pose
pose_prediction_ms: 6           # carry the platform pose this far past the glove state (latency + half a command period, 1 + 5 ms at 100 Hz; 17 at 30 Hz: docs/frames.md)
pose_prediction_noise_mps: 0.05   # velocities well below these are the estimate's noise: not carried into the pose
pose_prediction_noise_rad_s: 0.5
pose_rest_band_mm: 0.3          # a resting hand (each estimate within these of the mean since it came to rest)
pose_rest_band_mrad: 3.0        #   is placed by that mean over the last pose_rest_window_ms: the fingers do not
pose_rest_window_ms: 1000       #   follow the estimate's count flips (docs/frames.md); 0: every estimate as it is
# The sim lab's glove wearer and the platform's mocap user are two simulated
# people: the glove keeps its own fixed hand pose over the book. With a real
# glove worn on the platform's exoskeleton, set this to true.
use_platform_pose: false
grasp_engage_tolerance: 0.01     # hx/lookup/{glove}/grasp: a finger within this bend of its stop on a moving
grasp_release_tolerance: 0.05    #   object is at it; a grasp (thumb + another finger) holds until they are this far
fixed_hand_pose:                # world_from_palm (wrist frame) when no platform runs
  position: [0.05, -0.07, 0.042]    # above config/scenes/paper_scale.yaml's book (top at z = 0), right of the right hand
  rpy_deg: [0, 0, 0]            # palm down: wrist x = world x, y = world y, z (dorsal) = world z
