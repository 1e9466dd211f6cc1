# Glove on the platform: one hand, one world, both devices rendering the
# same scene (docs/frames.md). Run it with
#   deploy/run-lab --deployment config/deploy/glove_on_platform.yaml
# (or, built: build/bin/hx launch config/deploy/glove_on_platform.yaml --status-every 5).
#
# The simulated user's hand hangs in the platform (CMU-free scripted reach:
# config/cable/trajectories/reach_book.yaml): it lowers onto the paper-scale
# book, where the scene's god object holds it; the lookup service places the
# glove's hand model where the platform's forward kinematics put the
# effector (world_from_platform * platform_from_effector * effector_from_palm,
# hx/frames/static from hx_frames, predicted 6 ms ahead; a resting hand by
# the mean of its estimates), so the fingers stop at the book's surface in
# world coordinates. One simulated person: the glove's wearer is the
# platform's simulated hand (hx_dexmo_gateway --hand-from-platform reads
# hx/cable/{platform}/sim_truth) and closes the fingers at the end of its reach, once
# the hand rests on the book (about 4.4 s after the cable gateway starts).
name: glove_on_platform
working_directory: ../..
description: the glove on the platform's exoskeleton, one simulated hand, the paper-scale scene
nodes:
  - name: frames
    command: hx_frames
    args: [--name, frames]                   # config/frames.yaml
  - name: scene_service                      # loads the scene first (about 2 s)
    command: hx_scene_service
    args: [--name, scene_service]
  - name: tension_solver
    command: hx_tension_solver
    args: [--name, tension_solver]
  - name: lookup_service
    command: hx_lookup_service
    args: [--name, lookup_service, --config, config/glove/lookup_paper_scale.yaml, --platform-pose]
  - name: cable_gateway                      # after the scene: the hand reaches the book at t = 2..4 s
    command: hx_cable_gateway
    args: [--name, cable_gateway, --trajectory, config/cable/trajectories/reach_book.yaml]
    start_delay_s: 3.0
  - name: dexmo_gateway                      # one simulated person: the wearer closes the fingers at the
    command: hx_dexmo_gateway                #   end of the platform hand's reach (hx/cable/{platform}/sim_truth)
    args: [--name, dexmo_gateway, --hand-from-platform]
    start_delay_s: 1.0                       # any time: it waits for the hand
