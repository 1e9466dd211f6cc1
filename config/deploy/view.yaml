# The live view, beside a running lab (docs/live_view.md):
#   deploy/run-lab                                  # in one terminal
#   build/bin/hx launch config/deploy/view.yaml     # in another
# then open http://127.0.0.1:8765/ (the built-in page), or Foxglove:
# Open connection -> Foxglove WebSocket -> ws://127.0.0.1:8765.
# Works the same against `hx replay FILE` (the page only needs topics).
#
# hx_view draws the lab as Foxglove's schemas (hx/view/scene: the scene's
# meshes decimated for display; hx/view/live: strings coloured by tension,
# the effector, the hand's curves, hits and god objects; hx/view/transforms);
# hx_bridge serves every topic over the Foxglove WebSocket protocol and the
# page over HTTP, on 127.0.0.1 only, read-only.
name: view
working_directory: ../..
description: the live view (hx_view + hx bridge) for a lab already running on this domain
nodes:
  - name: view
    command: hx_view
    args: [--name, view]                      # config/scenes/service.yaml's scene, config/cable/platform.yaml
    # a lab of two gloves and two platforms: args: [--name, view, --gloves, 'right,left', --platforms, 'a,b']
  - name: bridge
    command: hx_bridge
    args: [--name, bridge]                    # ws://127.0.0.1:8765 and http://127.0.0.1:8765/
