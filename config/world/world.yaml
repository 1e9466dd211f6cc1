# hx_world (components/world, docs/scene.md "Movable objects"): the one owner
# of the movable objects' dynamics, stepped at the platform's 1 kHz.
scene: ../scenes/push.yaml        # relative to this file; --scene replaces it
step_hz: 1000
gravity_mps2: [0, 0, -9.81]
static_region_m:                  # static colliders built only where hands reach
  min: [-0.8, -0.6, -0.8]
  max: [0.8, 0.6, 0.8]
force_hold_ms: 5                  # a platform's newest object force acts this long at most
resume_wait_ms: 500               # at start: wait this long for the last published state
# resume_file: last_state.txt     # keep the last state on disk too (relative to this file):
#                                 # after kill -9 nobody holds the latched topic (transient local
#                                 # is the writer's), and a restart resumes from this file
