# hx_world for the grasp and lift (config/scenes/grasp_lift.yaml,
# config/deploy/grasp_lift.yaml): the hand the glove is worn on holds the cylinder.
scene: ../scenes/grasp_lift.yaml
step_hz: 1000
gravity_mps2: [0, 0, -9.81]
static_region_m:
  min: [-0.5, -0.5, -0.1]
  max: [0.5, 0.5, 0.5]
force_hold_ms: 5
resume_wait_ms: 500
