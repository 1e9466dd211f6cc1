# The glove with its commands from a Python script (no lookup or scene):
# the sim Dexmo gateway, and examples/python/glove_stiffness.py started
# beside it (docs/python.md).
#   build/bin/hx launch config/deploy/glove_python.yaml &
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/glove_stiffness.py --trials soft,hard,hard,soft
name: glove_python
description: sim Dexmo glove, commanded by a Python experiment script
nodes:
  - name: dexmo_gateway
    command: hx_dexmo_gateway
    args: [--name, dexmo_gateway]            # config/glove/sim.yaml
