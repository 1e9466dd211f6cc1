# The two-person lift (issue 27; tests/world_lift_test.cc, docs/scene.md
# "Two people lift one bar"), for hx_world. World frame = each platform's
# frame (both people's hands are mapped into the same virtual space: each
# platform's centre is the world origin), z up, metres. A 1 kg bar of
# 0.40 x 0.12 x 0.06 m rests on a narrow pedestal (top face z = -0.08 m);
# person a's open hand comes up under its -x end (x = -0.15 m), person b's
# under its +x end (x = +0.15 m), and together they lift it 4 cm off the
# pedestal: held level, each carries m g / 2 = 4.9 N.
name: lift
materials:
  - {name: wood, glove_stiffness: 1.2, friction: 0.4}
objects:
  - {name: pedestal, box: [0.06, 0.12, 0.10], translation: [0.0, 0.0, -0.13], material: wood}
  - name: bar
    box: [0.40, 0.12, 0.06]
    translation: [0.0, 0.0, -0.05]
    material: wood
    movable: {mass_kg: 1.0, restitution: 0.0}
