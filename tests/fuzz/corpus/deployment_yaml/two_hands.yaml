# Two hands, one book: a right and a left simulated glove close on the
# paper-scale book in one scene (docs/deployment.md, "Devices").
#   build/bin/hx launch config/deploy/two_hands.yaml --status-every 5
#
# The devices are declared once; hx launch starts for each glove its
# lookup service and its dexmo gateway, named after it (lookup_service and
# dexmo_gateway for the default glove "right"; lookup_service_left and
# dexmo_gateway_left), with --glove NAME and --side: the left glove's
# components load the hand model mirrored in x (hx::hand::mirrored), and
# each gateway simulates its own wearer. Their topics are hx/glove/right/...
# and hx/glove/left/...; the scene service serves both (--gloves right,left).
# The left hand lies beside the right one on the book, 8 cm to its +x
# (config/glove/lookup_paper_scale_left.yaml's fixed_hand_pose).
name: two_hands
working_directory: ../..        # the repository: relative paths below start there
description: left and right simulated gloves on the paper-scale book, one scene
devices:
  - {name: right, kind: glove}               # side: right (the default)
  - name: left
    kind: glove
    side: left
    nodes:                                   # this glove's own settings
      lookup_service: {args: [--config, config/glove/lookup_paper_scale_left.yaml]}
device_nodes:                                # every glove's
  lookup_service: {args: [--config, config/glove/lookup_paper_scale.yaml]}
  dexmo_gateway: {start_delay_s: 3.0}        # after the scene has loaded: the wearer closes the hand at once
nodes:
  - name: frames                             # the lab's static transforms, latched
    command: hx_frames
    args: [--name, frames, --config, config/frames/two_hands.yaml]
  - name: scene_service                      # loads the scene first (about 2 s)
    command: hx_scene_service
    args: [--name, scene_service, --gloves, "{gloves}"]   # config/scenes/service.yaml
