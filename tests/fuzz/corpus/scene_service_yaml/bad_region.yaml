scene: paper_scale.yaml
contact_region_m:
  min: [-0.6, .nan, -0.6]
  max: [0.6, 0.6, -0.85]
fingertip_proxy:
  radius_m: 0.008
haptics:
  proxy_radius_m: 0.04
  stiffness_n_per_m_per_a: 1e9
  damping_n_s_per_m: 5
  force_limit_n: 30
effector_contact_rate_hz: 0
