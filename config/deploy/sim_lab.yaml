# The simulated lab: what deploy/run-lab starts. The foundation demo graph
# (1 kHz source, 30 Hz filter) and the glove loop (seed 000): the sim Dexmo
# glove, the lookup service and the analytic scene stand-in, the simulated hand
# closing on a book. The device loops join it as they land.
#   build/bin/hx launch config/deploy/sim_lab.yaml --status-every 5
name: sim_lab
description: demo signal/filter + glove loop (sim Dexmo 100 Hz, lookup 30 Hz, analytic book scene)
nodes:
  - name: signal_source
    command: hx_probe
    args: [publish, --name, probe_publish, --topic, hx/demo/signal, --rate, "1000"]
  - name: filter
    command: hx_probe
    args: [filter, --name, probe_filter, --in, hx/demo/signal, --out, hx/demo/filtered, --rate, "30"]
  # Glove loop: hx/glove/state -> hx/lookup/frames -> hx/scene/curve_hits -> hx/glove/command.
  - name: analytic_scene        # TEST/DEMO STAND-IN for the scene service (same topics)
    command: hx_analytic_scene
    args: [--name, analytic_scene]   # default --scene <source>/config/scenes/analytic_book.yaml
  - name: lookup_service
    command: hx_lookup_service
    args: [--name, lookup_service]   # default --config <source>/config/glove/lookup.yaml
  - name: dexmo_gateway         # starts last: the simulated wearer closes the hand at once
    command: hx_dexmo_gateway
    args: [--name, dexmo_gateway]    # default --config <source>/config/glove/sim.yaml
    start_delay_s: 1.5
