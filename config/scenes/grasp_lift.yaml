# The grasp and lift (issue 27; docs/scene.md "Grasp"; config/deploy/grasp_lift.yaml,
# tests/world_grasp_test.cc), for hx_world and the scene service. World frame,
# z up, metres: the table top's upper face at z = 0.05, and on it the seed
# 001 cylinder (Fesharakifard et al. 2008, sec. 6: radius 60 mm; 100 mm
# high, 0.2 kg), upright, centred at (0.09, -0.08, 0.10). (On a pedestal
# barely wider than itself Bullet's cylinder-box contact never came to rest:
# the cylinder rocked and walked off it; on the wide table top it rests.) The glove's hand comes from -x, palm toward the
# cylinder, thumb up (config/frames/grasp_lift.yaml): the index, middle and
# ring fingers close around its far side, the thumb on its top, the little
# finger on the table.
name: grasp_lift
materials:
  - {name: wood, glove_stiffness: 1.2, friction: 0.5}
objects:
  - {name: table_top, box: [0.8, 0.8, 0.04], translation: [0.05, -0.05, 0.03], material: wood}
  - name: cylinder
    cylinder: {radius_m: 0.06, height_m: 0.10}
    translation: [0.09, -0.08, 0.10]
    material: wood
    movable: {mass_kg: 0.2, restitution: 0.0}
