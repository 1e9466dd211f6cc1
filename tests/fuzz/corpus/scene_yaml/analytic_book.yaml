name: analytic_book
materials:
  - {name: wood, stiffness: 1.5, friction: 0.5}
  - {name: book, stiffness: 1.0, friction: 0.6}
boxes:
  - name: table_top
    pose: {position: [0.0, 0.10, 0.058]}
    size_m: [0.80, 0.60, 0.04]
    material: wood
  - name: book
    pose: {position: [0.030, 0.070, 0.093]}
    size_m: [0.17, 0.24, 0.03]
    material: book
