# Two people, two platforms, one world: string platforms a and b, each with
# its simulated (mocap-driven) hand, in one scene (docs/deployment.md,
# "Devices").
#   build/bin/hx launch config/deploy/two_platforms.yaml --status-every 5
#
# hx launch starts for each platform its tension solver and its cable
# gateway (tension_solver and cable_gateway for the default platform "a";
# tension_solver_b and cable_gateway_b), with --platform NAME: their topics
# are hx/cable/a/... and hx/cable/b/...; the scene service serves both
# (--platforms a,b). Each platform has its branch of the frame tree
# (config/frames/two_platforms.yaml): a above the book as in the simulated
# lab, b beside it, so the two people's hands touch the same table.
#
# Supervision is per node: a crash of platform a's solver makes a's gateway
# hold every string at Tmin (its command_timeouts count it) until hx launch
# has restarted the solver; platform b goes on (tests/two_platforms_test.cc).
# Two 1 kHz platforms take most of this 2-core machine (docs/performance.md).
name: two_platforms
working_directory: ../..        # the repository: relative paths below start there
description: string platforms a and b, simulated, in one paper-scale scene
devices:
  - {name: a, kind: platform}
  - {name: b, kind: platform}
nodes:
  - name: frames                             # the lab's static transforms, latched
    command: hx_frames
    args: [--name, frames, --config, config/frames/two_platforms.yaml]
  - name: scene_service                      # loads the scene first (about 2 s)
    command: hx_scene_service
    args: [--name, scene_service, --platforms, "{platforms}"]   # config/scenes/service.yaml
