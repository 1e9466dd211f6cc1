# Lookup service (components/lookup): sampled forward model and F⁻¹.
samples: 128                    # vertices per finger curve, β uniform in [0, 1]
joint_angle_attributes: false   # also store every driven joint angle per vertex
mode: intersection              # intersection | god_object (seed 000 VII-A: intersection is more stable)
refinement: none                # none | exact (re-evaluate F inside the hit segment)
refine_iterations: 6
god_object_contact_margin_m: 0.0
materials:                      # id -> stiffness a in [0, 1.5]
  - {id: 0, name: default, stiffness: 1.0}
  - {id: 1, name: soft, stiffness: 0.3}
  - {id: 2, name: rigid, stiffness: 1.5}
