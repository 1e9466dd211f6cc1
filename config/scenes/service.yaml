# hx_scene_service configuration.
scene: paper_scale.yaml                 # relative to this file
# Where the platform sits in the world is not set here: config/frames.yaml
# (world_from_platform), published by hx_frames on hx/frames/static.
# FCL models (proxies, contacts) exist only for colliders meeting this world
# box: where the hands can reach (the glove's hand around the world origin,
# the platform's centre 0.25 m above it).
contact_region_m:
  min: [-0.6, -0.6, -0.6]
  max: [0.6, 0.6, 0.85]
fingertip_proxy:
  radius_m: 0.008                        # god-object sphere of a glove fingertip
haptics:                                 # platform: god object + spring-damper
  proxy_radius_m: 0.04                   # effector sphere
  stiffness_n_per_m_per_a: 1000          # spring = this x the material's stiffness a
  damping_n_s_per_m: 5
  force_limit_n: 30                      # the hand's maximum continuous force (seed 001): static + boxes
  # The coupling with hx_world's movable boxes (hx/world/objects), as the demo
  # environment's (config/cable/demo_env_world.yaml; docs/scene.md "Coupling"):
  # b_o = 20 > k_o (T/2 + delay) = 3000 (0.0005 + 0.005) = 16.5 N s/m.
  object_stiffness_n_per_m: 3000
  object_damping_n_s_per_m: 20
effector_contact_rate_hz: 100            # hx/scene/{platform}/effector_contact (a report): at most this often
