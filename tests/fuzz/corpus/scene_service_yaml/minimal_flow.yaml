scene: /usr/share/hx/book.yaml
contact_region_m: {min: [-1, -1, -1], max: [1, 1, 2]}
fingertip_proxy: {radius_m: 0.001}
haptics: {proxy_radius_m: 0.2, stiffness_n_per_m_per_a: 0, damping_n_s_per_m: 1000, force_limit_n: 200}
effector_contact_rate_hz: 1000
