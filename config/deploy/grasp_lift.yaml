# The grasp and lift (issue 27, docs/scene.md "Grasp"): the glove on the
# platform closes on the seed 001 cylinder, lifts it and lets it fall.
#   deploy/run-lab --deployment config/deploy/grasp_lift.yaml
#   (built: build/bin/hx launch config/deploy/grasp_lift.yaml --status-every 2)
#   build/bin/hx echo hx/lookup/right/grasp      # held_object 0 while held
#
# One simulated person (config/cable/trajectories/grasp_lift.yaml): the
# hand moves in beside the cylinder on the table (config/scenes/
# grasp_lift.yaml), the glove's wearer closes the fingers around it, the
# hand lifts it 8 cm and holds it (the platform carries its weight: the
# demo environment couples the held cylinder to the hand), then the wearer
# opens the hand and the cylinder falls back. The scene service answers the
# glove's curves against the cylinder at hx_world's poses; the lookup says
# which object the fingers hold (hx/lookup/right/grasp).
name: grasp_lift
working_directory: ../..
description: the glove on the platform grasps the seed 001 cylinder, lifts it and lets it fall
nodes:
  - name: frames
    command: hx_frames
    args: [--name, frames, --config, config/frames/grasp_lift.yaml]
  - name: world                              # the cylinder's dynamics (Bullet, 1 kHz)
    command: hx_world
    args: [--name, world, --config, config/world/grasp_lift.yaml]
  - name: scene_service                      # the glove's curves against the table and the cylinder
    command: hx_scene_service
    args: [--name, scene_service, --scene, config/scenes/grasp_lift.yaml, --platforms, none]
  - name: demo_environment                   # the platform's hand: the held cylinder's coupling
    command: hx_demo_environment
    args: [--name, demo_environment, --world, --grasp-glove, right, --config, config/cable/demo_env_world.yaml]
  - name: tension_solver
    command: hx_tension_solver
    args: [--name, tension_solver]
  - name: lookup_service
    command: hx_lookup_service
    args: [--name, lookup_service, --platform-pose]
  - name: cable_gateway                      # the simulated person's hand
    command: hx_cable_gateway
    args: [--name, cable_gateway, --trajectory, config/cable/trajectories/grasp_lift.yaml]
    start_delay_s: 2.0
  - name: dexmo_gateway                      # the same person's fingers: close at the reach's end, open after the carry
    command: hx_dexmo_gateway
    args: [--name, dexmo_gateway, --hand-from-platform, --release-after-carry-mm, "30"]
    start_delay_s: 1.0
