# The foundation demo graph (demo.yaml) with the session recorded: the recorder
# node writes every topic to recordings/hx-YYYYmmdd-HHMMSS.mcap (MCAP, opens in
# Foxglove; `hx info` / `hx replay` read it). Like every node, it is restarted
# if it fails (restart: on-failure), and the lab keeps running. Stopping the launch (Ctrl-C) closes the file cleanly.
# Any deployment records the same way with the `recorder` entry below, listed
# first: hx launch starts nodes in order and stops them in reverse, so the
# recorder sees the first and the last sample (topics that appear later are
# picked up as they appear).
#   build/bin/hx launch config/deploy/demo_recorded.yaml --status-every 5
name: demo_recorded
description: demo + recorder (every topic to recordings/*.mcap)
nodes:
  - name: recorder
    command: hx_recorder
    args: [--name, recorder, --output-dir, recordings]
  - name: signal_source
    command: hx_probe
    args: [publish, --name, probe_publish, --topic, hx/demo/signal, --rate, "1000"]
  - name: filter
    command: hx_probe
    args: [filter, --name, probe_filter, --in, hx/demo/signal, --out, hx/demo/filtered, --rate, "30"]
