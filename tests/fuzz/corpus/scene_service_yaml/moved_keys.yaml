scene: paper_scale.yaml
world_from_platform_translation_m: [0, 0, 0.25]
reachable_half_extent_m: 0.5
contact_region_m: {min: [-0.6, -0.6, -0.6], max: [0.6, 0.6, 0.85]}
