# A lab across three machines (docs/deployment.md): the simulated lab of
# sim_lab.yaml, split the way labs run it.
#   devices      next to the glove and the cable units: the two gateways
#   compute      scene, lookup and tension solver
#   workstation  records every topic (and runs the tools: hx status, hx echo)
# On each machine: hx launch config/deploy/three_hosts.yaml --host NAME
# (--host may be left out when the machine has that host's address). The
# addresses are examples: put your lab interfaces' addresses here.
#
# discovery: simple (the default) finds the other hosts through their
# addresses as unicast initial peers, no multicast; shared memory between
# the processes of one host, UDP between hosts. mode: server uses Fast DDS
# discovery servers instead (fast-discovery-server, started by hx launch on
# the hosts listed, a server's id being its position):
#   discovery: {mode: server, servers: [compute, workstation], port: 11811}
name: three_hosts
working_directory: ../..        # the repository on every host
description: glove + platform loops split over a device host, a compute host and a workstation
hosts:
  - name: devices
    address: 10.88.0.11
  - name: compute
    address: 10.88.0.12
  - name: workstation
    address: 10.88.0.13
discovery:
  mode: simple
nodes:
  - name: frames
    host: compute
    command: hx_frames
    args: [--name, frames]
  - name: scene_service
    host: compute
    command: hx_scene_service
    args: [--name, scene_service]
  - name: tension_solver
    host: compute
    command: hx_tension_solver
    args: [--name, tension_solver]
  - name: lookup_service
    host: compute
    command: hx_lookup_service
    args: [--name, lookup_service, --config, config/glove/lookup_paper_scale.yaml]
  - name: cable_gateway
    host: devices
    command: hx_cable_gateway
    args: [--name, cable_gateway]
  - name: dexmo_gateway
    host: devices
    command: hx_dexmo_gateway
    args: [--name, dexmo_gateway]
    start_delay_s: 3.0
  - name: recorder
    host: workstation
    command: hx_recorder
    args: [--name, recorder, --output-dir, recordings]
