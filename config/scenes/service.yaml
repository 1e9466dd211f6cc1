# hx_scene_service configuration.
scene: paper_scale.yaml                 # relative to this file
# Where the cable platform's frame (origin at the frame centre) sits in the
# scene's world (z up): its centre 0.25 m above the book on the table.
world_from_platform_translation_m: [0.0, 0.0, 0.25]
# FCL models (proxies, contacts) exist only for colliders within this box
# around the world origin (the glove's hand) and around the platform.
reachable_half_extent_m: 0.6
fingertip_proxy:
  radius_m: 0.008                        # god-object sphere of a glove fingertip
haptics:                                 # platform: god object + spring-damper
  proxy_radius_m: 0.04                   # effector sphere
  stiffness_n_per_m_per_a: 1000          # spring = this x the material's stiffness a
  damping_n_s_per_m: 5
  force_limit_n: 30                      # the hand's maximum continuous force (seed 001)
effector_contact_rate_hz: 100            # hx/scene/effector_contact (a report): at most this often
