# Devices in a lab file with hosts: a glove mounted on platform a, a left
# glove, a second platform; device_nodes moves the computing nodes to the
# compute host, a device's own nodes override them.
name: devices_on_hosts
working_directory: ../..
hosts:
  - {name: devices, address: 10.88.0.11}
  - {name: compute, address: 10.88.0.12}
devices:
  - {name: a, kind: platform, host: devices}
  - {name: right, kind: glove, mounted_on: a, host: devices}
  - name: left
    kind: glove
    side: left
    host: devices
    nodes:
      lookup_service: {args: [--config, config/glove/lookup_paper_scale_left.yaml], restart: always}
  - {name: b, kind: platform, host: devices}
device_nodes:
  lookup_service: {host: compute, args: [--config, config/glove/lookup_paper_scale.yaml]}
  tension_solver: {host: compute, max_restarts: 3}
  dexmo_gateway: {start_delay_s: 1.0}
nodes:
  - {name: frames, host: compute, command: hx_frames, args: [--name, frames]}
  - name: scene_service
    host: compute
    command: hx_scene_service
    args: [--name, scene_service, --gloves, "{gloves}", --platforms, "{platforms}"]
