# The simulated lab: what deploy/run-lab starts (build/bin/hx launch
# config/deploy/sim_lab.yaml --status-every 5; add --record recordings to
# record every topic to recordings/hx-*.mcap).
#
# Glove loop (seed 000; a command per 100 Hz glove state): sim Dexmo glove → lookup service → scene
# service (Embree curve queries on the paper-scale scene: 904k triangles,
# 1013 colliders) → glove commands; the simulated hand closes on the book.
# Platform loop (seed 001, 1 kHz): sim cable units with the mocap-driven hand
# → tension solver → scene service (FCL god object + spring-damper, the
# platform 0.25 m above the book: config/frames.yaml, from hx_frames) →
# wrench request → tensions.
#
# Supervision (hx launch): a node whose process ends is started again after
# 0.1 s, doubling per restart up to 1 s (restart: on-failure, the default;
# also never or always), and given up after max_restarts (5) within
# restart_window_s (60); the device gateways hold their safe outputs
# meanwhile. stop_on_exit: true on a node stops the whole lab when it stops
# for good (default false).
name: sim_lab
working_directory: ../..        # the repository: relative paths below start there
description: glove + platform loops on the paper-scale scene, simulated devices
nodes:
  - name: frames                 # the lab's static transforms, latched (config/frames.yaml)
    command: hx_frames
    args: [--name, frames]
  - name: scene_service          # loads the scene first (about 2 s)
    command: hx_scene_service
    args: [--name, scene_service]            # config/scenes/service.yaml
  - name: tension_solver
    command: hx_tension_solver
    args: [--name, tension_solver]           # config/cable/platform.yaml
  - name: cable_gateway
    command: hx_cable_gateway
    args: [--name, cable_gateway]            # config/cable/gateway.yaml (sim, CMU 01_01 right hand)
  - name: lookup_service
    command: hx_lookup_service
    args: [--name, lookup_service, --config, config/glove/lookup_paper_scale.yaml]
  - name: dexmo_gateway          # starts last: the simulated wearer closes the hand at once
    command: hx_dexmo_gateway
    args: [--name, dexmo_gateway]            # config/glove/sim.yaml
    start_delay_s: 3.0
