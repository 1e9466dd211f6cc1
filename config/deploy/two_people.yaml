# Two people, two platforms, across hosts (docs/deployment.md, "Two people
# across hosts"): each person's string platform has its gateway on a device
# host of its own; the compute host runs the world (the frames, the demo
# scene of each platform: walls 300 mm apart) and both tension solvers; the
# workstation records every topic of both.
#   device-a     platform a's hx_cable_gateway (cable_gateway)
#   device-b     platform b's hx_cable_gateway (cable_gateway_b)
#   compute      hx_frames, hx_demo_environment per platform, tension_solver, tension_solver_b
#   workstation  hx_recorder (and the tools: hx status, hx echo, hx info)
# On each machine: hx launch config/deploy/two_people.yaml --host NAME. The
# addresses are examples: put your lab interfaces' addresses here.
#
# Each simulated person pushes 10 N into the +x wall of their platform's
# scene (config/cable/trajectories/wall_push.yaml). The gateways run on the
# wall clock (realtime), as with real devices each on its own machine;
# tests/two_people_test.cc runs the four hosts in network namespaces of one
# 2-core machine and puts the simulated platforms on their lockstep clock
# there (gateway.clock, gateway/cable/README.md): two 1 kHz platforms and
# their loops overload it, and the test judges the wall, not the scheduler.
name: two_people
working_directory: ../..        # the repository on every host
description: two people, each on a string platform pushing into a wall, over two device hosts, a compute host and a workstation
hosts:
  - {name: device-a, address: 10.88.0.21}
  - {name: device-b, address: 10.88.0.22}
  - {name: compute, address: 10.88.0.23}
  - {name: workstation, address: 10.88.0.24}
devices:
  - {name: a, kind: platform, host: device-a}
  - {name: b, kind: platform, host: device-b}
device_nodes:
  tension_solver: {host: compute}            # beside the scene; the device hosts keep only the 1 kHz gateways
  cable_gateway:
    args: [--trajectory, config/cable/trajectories/wall_push.yaml]
nodes:
  - name: frames                             # each platform's place in the world (a viewer's)
    host: compute
    command: hx_frames
    args: [--name, frames, --config, config/frames/two_platforms.yaml]
  - name: demo_environment                   # platform a's walls (config/cable/demo_env.yaml)
    host: compute
    command: hx_demo_environment
    args: [--name, demo_environment, --platform, a]
  - name: demo_environment_b                 # platform b's
    host: compute
    command: hx_demo_environment
    args: [--name, demo_environment_b, --platform, b]
  - name: recorder
    host: workstation
    command: hx_recorder
    args: [--name, recorder, --output-dir, recordings]
