# The foundation demo graph: a 1 kHz signal source and a 30 Hz filter.
#   build/bin/hx launch config/deploy/demo.yaml --status-every 5
name: demo
description: 1 kHz hx/demo/signal -> 30 Hz hx/demo/filtered
nodes:
  - name: signal_source
    command: hx_probe
    args: [publish, --name, probe_publish, --topic, hx/demo/signal, --rate, "1000"]
  - name: filter
    command: hx_probe
    args: [filter, --name, probe_filter, --in, hx/demo/signal, --out, hx/demo/filtered, --rate, "30"]
