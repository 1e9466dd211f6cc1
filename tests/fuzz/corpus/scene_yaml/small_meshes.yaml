name: small
mesh_root: /usr/share/assimp/models
materials:
  - {name: wood,  glove_stiffness: 1.2, friction: 0.5}
  - {name: paper, glove_stiffness: 0.8, friction: 0.6}
  - {name: toy,   glove_stiffness: 0.5, friction: 0.8}
meshes:
  - name: duck
    file: PLY/cube.ply
    unit_scale: 0.1
    up_axis: y
    anchor: bottom_center
  - name: wuson
    file: OBJ/box.obj
    unit_scale: 0.1
    up_axis: y
    anchor: bottom_center
objects:
  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0.0, 0.0, -0.05], material: wood}
  - {name: table_leg_1, box: [0.05, 0.05, 0.68], translation: [ 0.55,  0.35, -0.41], material: wood}
  - {name: table_leg_2, box: [0.05, 0.05, 0.68], translation: [-0.55,  0.35, -0.41], material: wood}
  - {name: table_leg_3, box: [0.05, 0.05, 0.68], translation: [ 0.55, -0.35, -0.41], material: wood}
  - {name: table_leg_4, box: [0.05, 0.05, 0.68], translation: [-0.55, -0.35, -0.41], material: wood}
  - {name: book, box: [0.24, 0.17, 0.03], translation: [0.0, 0.0, -0.015], rpy_deg: [0, 0, 10], material: paper}
  - {name: duck, mesh: duck, translation: [0.35, 0.2, -0.03], rpy_deg: [0, 0, -30], material: toy}
  - {name: wuson, mesh: wuson, translation: [-0.35, 0.15, -0.03], rpy_deg: [0, 0, 90], scale: [1.0, 1.0, 1.2], material: toy}
