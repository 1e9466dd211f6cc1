# The push scenario (tests/world_push_test.cc, docs/scene.md "Movable
# objects"), for hx_world. World frame = the demo environment's (the
# platform's frame, z up, metres). The table top's upper face is z = -0.10 m;
# a 0.5 kg box of 0.12 x 0.12 x 0.10 m rests on it centred at x = y = 0, its
# -x face at x = -0.06 m, where the simulated hand
# (config/cable/trajectories/push_box.yaml) pushes it along +x at 0.1 m/s.
# Both surfaces are wood (mu 0.4): sliding, the box resists mu m g = 1.96 N.
name: push
materials:
  - {name: wood, glove_stiffness: 1.2, friction: 0.4}
objects:
  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0.0, 0.0, -0.12], material: wood}
  - name: box
    box: [0.12, 0.12, 0.10]
    translation: [0.0, 0.0, -0.05]
    material: wood
    movable: {mass_kg: 0.5, restitution: 0.0}
