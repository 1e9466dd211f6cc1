# Two people lift one box together, on one machine (issue 27, docs/scene.md
# "Two people lift one bar"): two string platforms a and b, each with its
# simulated person (config/cable/trajectories/lift_a.yaml, lift_b.yaml:
# the open hand rises under one end of the bar), one world (hx_world,
# config/world/lift.yaml: a 1 kg bar on a pedestal) that both hands act on,
# and each platform's demo environment rendering the bar at its newest pose.
#   build/bin/hx launch config/deploy/two_people_lift.yaml --status-every 5
#   build/bin/hx echo hx/world/objects -n 1      # the bar, lifted 4 cm
# Each person then feels about half of its weight (4.9 N up). Two 1 kHz
# platforms take most of a 2-core machine (docs/performance.md);
# tests/world_lift_test.cc runs the same lab over three hosts.
name: two_people_lift
working_directory: ../..        # the tree this file is in (config/... below)
description: two people, two string platforms, lift one bar in one world
devices:
  - name: a
    kind: platform
    nodes:
      cable_gateway: {args: [--trajectory, config/cable/trajectories/lift_a.yaml]}
  - name: b
    kind: platform
    nodes:
      cable_gateway: {args: [--trajectory, config/cable/trajectories/lift_b.yaml]}
nodes:
  - name: world                              # the bar's dynamics, both hands' forces
    command: hx_world
    args: [--name, world, --config, config/world/lift.yaml, --platforms, "{platforms}"]
  - name: demo_environment                   # platform a's hand against the bar
    command: hx_demo_environment
    args: [--name, demo_environment, --platform, a, --world, --config, config/cable/demo_env_world.yaml]
  - name: demo_environment_b                 # platform b's
    command: hx_demo_environment
    args: [--name, demo_environment_b, --platform, b, --world, --config, config/cable/demo_env_world.yaml]
