# Person b of the two-person lift (config/deploy/two_people_lift.yaml,
# config/scenes/lift.yaml): the open hand (its sphere at the 85 mm stop of
# the grasp DOF, as in the push) 2 cm under the bar's +x end (x = 0.15 m,
# the sphere's top at z = -0.10 m, the bar's underside at -0.08 m); from
# t = 0.5 s it rises 6 cm at 5 cm/s (touching at 0.9 s, lifting the bar 4 cm
# off its pedestal) and holds it there from t = 1.7 s.
type: grasp_closing
position_m: [0.15, 0.0, -0.185]
grasp_radius_m: 0.085
closed_radius_m: 0.085
rate_mps: 0.0
move_m: [0.0, 0.0, 0.06]
move_speed_mps: 0.05
move_start_s: 0.5
