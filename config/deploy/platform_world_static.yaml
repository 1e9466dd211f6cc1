# config/deploy/platform_world.yaml without the world: the same loop and
# demo environment configuration (config/cable/demo_env_world.yaml), nothing
# movable (bench/platform_env.sh compares the two in one run).
name: platform_world_static
working_directory: ../..        # the tree this file is in (config/... below)
description: 8-string platform, sim units, the world's scene without hx_world
nodes:
  - name: cable_gateway
    command: hx_cable_gateway
  - name: tension_solver
    command: hx_tension_solver
  - name: demo_environment
    command: hx_demo_environment
    args: [--config, config/cable/demo_env_world.yaml]
