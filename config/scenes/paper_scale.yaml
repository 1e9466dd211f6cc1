# Paper-scale scene (Fig. 12 of the Dexmo paper: a book on a table in an
# architectural visualisation; 898,675 triangles across 668 colliders there).
# Assembled from the assimp test models (Debian package assimp-testmodels).
# World frame: metres, z up. The book lies on the table, its top surface at
# z = 0 and centred on the world origin; the table top is at z = -0.03; the
# house's ground floor is at z = -0.75. The hand's +-0.5 m workspace around
# the origin touches only the table, the book and the small objects on it.
# Composition and counts: docs/scene.md.
name: paper_scale
mesh_root: /usr/share/assimp/models
materials:
  - {name: building, glove_stiffness: 1.5, friction: 0.6}
  - {name: wood,     glove_stiffness: 1.2, friction: 0.5}
  - {name: paper,    glove_stiffness: 0.8, friction: 0.6}
  - {name: metal,    glove_stiffness: 1.5, friction: 0.3}
  - {name: skin,     glove_stiffness: 0.4, friction: 0.9}
  - {name: ceramic,  glove_stiffness: 1.4, friction: 0.4}
  - {name: toy,      glove_stiffness: 0.5, friction: 0.8}
meshes:
  - name: house        # IFC (z up in the file; assimp's IFC importer turns it y up), metres
    file: IFC/AC14-FZK-Haus.ifc
    unit_scale: 1.0
    up_axis: y
  - name: engine       # glTF 2 binary: y up, millimetres
    file: glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
    unit_scale: 0.001
    up_axis: y
    anchor: bottom_center
  - name: human        # Collada (zae): y up, metres, 1.66 m tall
    file: Collada/human.zae
    unit_scale: 1.0
    up_axis: y
    anchor: bottom_center
  - name: teapots      # Collada: three teapots, y up after import
    file: Collada/teapots.DAE
    unit_scale: 0.2
    up_axis: y
    anchor: bottom_center
  - name: duck
    file: Collada/duck.dae
    unit_scale: 0.1
    up_axis: y
    anchor: bottom_center
  - name: wuson
    file: PLY/Wuson.ply
    unit_scale: 0.1
    up_axis: y
    anchor: bottom_center
objects:
  # The house: the free spot (5.25, 3.0) of its ground floor (IFC metres,
  # floor at 0) is moved under the world origin.
  - {name: house, mesh: house, translation: [-5.25, -3.0, -0.75], material: building}
  # Table and book (Fig. 12).
  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [0.0, 0.0, -0.05], material: wood}
  - {name: table_leg_1, box: [0.05, 0.05, 0.68], translation: [ 0.55,  0.35, -0.41], material: wood}
  - {name: table_leg_2, box: [0.05, 0.05, 0.68], translation: [-0.55,  0.35, -0.41], material: wood}
  - {name: table_leg_3, box: [0.05, 0.05, 0.68], translation: [ 0.55, -0.35, -0.41], material: wood}
  - {name: table_leg_4, box: [0.05, 0.05, 0.68], translation: [-0.55, -0.35, -0.41], material: wood}
  - {name: book, box: [0.24, 0.17, 0.03], translation: [0.0, 0.0, -0.015], rpy_deg: [0, 0, 10], material: paper}
  # Small objects on the table, away from the book.
  - {name: teapots_1, mesh: teapots, translation: [ 0.45,  0.28, -0.03], rpy_deg: [0, 0, 15], material: ceramic}
  - {name: teapots_2, mesh: teapots, translation: [-0.45,  0.28, -0.03], rpy_deg: [0, 0, 160], material: ceramic}
  - {name: teapots_3, mesh: teapots, translation: [ 0.45, -0.28, -0.03], rpy_deg: [0, 0, -40], material: ceramic}
  - {name: teapots_4, mesh: teapots, translation: [-0.45, -0.28, -0.03], axis_angle: [0, 0, 1, 2.0], material: ceramic}
  - {name: duck_1, mesh: duck, translation: [0.3, -0.05, -0.03], rpy_deg: [0, 0, -30], material: toy}
  - {name: duck_2, mesh: duck, translation: [-0.3, 0.0, -0.03], rpy_deg: [0, 0, 200], scale: 0.8, material: toy}
  - {name: wuson, mesh: wuson, translation: [-0.3, -0.22, -0.03], rpy_deg: [0, 0, 90], material: toy}
  # People in the rooms and the garden.
  - {name: human_1, mesh: human, translation: [ 4.25,  2.5, -0.75], rpy_deg: [0, 0, 180], material: skin}
  - {name: human_2, mesh: human, translation: [-3.25,  4.25, -0.75], rpy_deg: [0, 0, 45], material: skin}
  - {name: human_3, mesh: human, translation: [ 0.25,  4.0, -0.75], rpy_deg: [0, 0, -90], material: skin}
  - {name: human_4, mesh: human, translation: [ 0.0, -7.5, -0.75], scale: [1.0, 1.0, 1.05], material: skin}
  # Engine exhibits in a row in the garden.
  - {name: engine_1, mesh: engine, translation: [-6.0, -8.5, -0.75], rpy_deg: [0, 0, 90], material: metal}
  - {name: engine_2, mesh: engine, translation: [-3.5, -8.5, -0.75], rpy_deg: [0, 0, 90], material: metal}
  - {name: engine_3, mesh: engine, translation: [-1.0, -9.5, -0.75], rpy_deg: [0, 0, 90], material: metal}
  - {name: engine_4, mesh: engine, translation: [ 1.5, -9.5, -0.75], rpy_deg: [0, 0, 90], material: metal}
  - {name: engine_5, mesh: engine, translation: [ 4.0, -8.5, -0.75], rpy_deg: [0, 0, 90], scale: 1.5, material: metal}
  - {name: engine_6, mesh: engine, translation: [ 6.5, -8.5, -0.75], rpy_deg: [0, 0, 90], material: metal}
