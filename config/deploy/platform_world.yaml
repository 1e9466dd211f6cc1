# The platform loop with a moving world (issue 27, docs/scene.md "Movable
# objects"): sim cable gateway (mocap-driven hand) → tension solver → the
# demo environment touching hx_world's box (config/scenes/push.yaml, Bullet
# at 1 kHz); the walls moved out of the hand's reach
# (config/cable/demo_env_world.yaml).
#   build/bin/hx launch config/deploy/platform_world.yaml --status-every 5
#   build/bin/hx echo hx/world/objects -n 1
# config/deploy/platform_world_static.yaml is the same loop without the
# world (bench/platform_env.sh compares the two in one run).
name: platform_world
working_directory: ../..        # the tree this file is in (config/... below)
description: 8-string platform, sim units, one movable box on a table (hx_world)
nodes:
  - name: world
    command: hx_world
  - name: cable_gateway
    command: hx_cable_gateway
  - name: tension_solver
    command: hx_tension_solver
  - name: demo_environment
    command: hx_demo_environment
    args: [--world, --config, config/cable/demo_env_world.yaml]
