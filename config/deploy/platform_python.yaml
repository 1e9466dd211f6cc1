# The platform loop with its environment in Python: sim cable gateway
# (mocap-driven hand) → tension solver → examples/python/virtual_wall.py
# (started beside it, not by hx launch; docs/python.md).
#   build/bin/hx launch config/deploy/platform_python.yaml &
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/virtual_wall.py
name: platform_python
description: 8-string platform, sim units, the environment a Python script
nodes:
  - name: cable_gateway
    command: hx_cable_gateway
  - name: tension_solver
    command: hx_tension_solver
