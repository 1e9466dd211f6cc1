# The push scenario (tests/world_push_test.cc, docs/scene.md "Movable
# objects"): a table whose top is z = -0.17 m in the platform's frame... no:
# world frame = the demo environment's platform frame (z up, metres). The
# table top's upper face is z = -0.10 m; a 0.5 kg box (0.10 x 0.10 x 0.06 m)
# rests on it, its -x face at x = 0, where the platform hand (the effector
# sphere, radius 0.04 m) pushes it along +x.
name: push
materials:
  - {name: wood, glove_stiffness: 1.2, friction: 0.4}
objects:
  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0.0, 0.0, -0.12], material: wood}
  - name: box
    box: [0.10, 0.10, 0.06]
    translation: [0.05, 0.0, -0.07]
    material: wood
    movable: {mass_kg: 0.5, restitution: 0.0}
