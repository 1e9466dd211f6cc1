# The simulated lab: what deploy/run-lab starts. For now the foundation demo
# graph (1 kHz source, 30 Hz filter); the device loops join it as they land.
#   build/bin/hx launch config/deploy/demo.yaml --status-every 5
name: sim_lab
description: 1 kHz hx/demo/signal -> 30 Hz hx/demo/filtered
nodes:
  - name: signal_source
    command: hx_probe
    args: [publish, --name, probe_publish, --topic, hx/demo/signal, --rate, "1000"]
  - name: filter
    command: hx_probe
    args: [filter, --name, probe_filter, --in, hx/demo/signal, --out, hx/demo/filtered, --rate, "30"]
