# Analytic stand-in scene for the glove loop (hx_analytic_scene,
# components/lookup/node): a table top and a book-sized box
# (0.24 × 0.17 × 0.03 m) lying on it, under the simulated hand.
# The hand is fixed at config/glove/lookup.yaml `fixed_hand_pose`
# (wrist at (0, 0, 0.15) m, palm down: wrist x ulnar = world x, y distal =
# world y, z dorsal = world z). In the wrist frame the book's centre is at
# (0.030, 0.070, -0.057) m: the fingers close onto its top face, the thumb
# onto its radial side (as in gateway/dexmo/test/glove_grasp_test.cc).
# World frame z up, metres. Poses: {position, rpy_deg: [roll, pitch, yaw]}.
name: analytic_book
materials:                       # material_id = index in this list
  - {name: wood, stiffness: 1.5, friction: 0.5}   # the table
  - {name: book, stiffness: 1.0, friction: 0.6}   # τ(1.0) = 0.344 N·m > the wearer's 0.15 N·m
boxes:
  - name: table_top
    pose: {position: [0.0, 0.10, 0.058]}
    size_m: [0.80, 0.60, 0.04]   # top face at z = 0.078
    material: wood
  - name: book
    pose: {position: [0.030, 0.070, 0.093]}
    size_m: [0.17, 0.24, 0.03]   # lies on the table: z 0.078 .. 0.108
    material: book
