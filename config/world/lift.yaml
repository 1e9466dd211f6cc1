# hx_world for the two-person lift (config/scenes/lift.yaml,
# config/deploy/two_people_lift.yaml): both platforms' hands act on the bar.
scene: ../scenes/lift.yaml
step_hz: 1000
gravity_mps2: [0, 0, -9.81]
static_region_m:
  min: [-0.8, -0.6, -0.8]
  max: [0.8, 0.6, 0.8]
force_hold_ms: 5
resume_wait_ms: 500
