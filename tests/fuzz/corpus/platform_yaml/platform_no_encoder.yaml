frame:
  half_width_x_m: 0.5
  half_width_y_m: 0.5
  half_width_z_m: 0.5
tension:
  min_n: 1.0
  max_n: 30.0
grasp_radius:
  min_m: 0.040
  max_m: 0.085
