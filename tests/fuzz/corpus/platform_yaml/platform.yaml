# 8-string 7-DOF platform with grasp exoskeleton
# (Fesharakifard et al., JCISE 2008, seed 001_274a161f7016f15a; see
# components/tension/include/hx/tension/geometry.h for the frames).
#
# Frame: a cube around the hand workspace (paper: cubic frame; the simulated
# walls in sec. 6 are 300 mm apart). 1 m cube: a = b = c = 0.5 m.
frame:
  half_width_x_m: 0.5
  half_width_y_m: 0.5
  half_width_z_m: 0.5
# Tension limits per string. Tmin keeps strings taut (paper sec. 4: free-space
# force below 1 N; sec. 8: attained force between 1 and 30 N). Tmax: the
# brushless motor's maximum force, 30 N (sec. 5).
tension:
  min_n: 1.0
  max_n: 30.0
# Radius of the effector circle (grasp DOF). Paper sec. 6: largest radius
# 85 mm, grasped cylinder 60 mm; 40 mm is a closed hand.
grasp_radius:
  min_m: 0.040
  max_m: 0.085
# Length encoder (sec. 5: 500-hole disk on its own small pulley). 10 mm
# pulley, one count per hole: quantum = pi * 0.010 / 500 = 62.8 um.
encoder:
  counts_per_rev: 500
  edges_per_count: 1
  pulley_diameter_m: 0.010
