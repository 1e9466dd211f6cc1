# The platform loop on the paper's demo environment (seed 001, sec. 6):
# sim cable gateway (mocap-driven hand) → tension solver → demo environment.
#   build/bin/hx launch config/deploy/platform_demo.yaml --status-every 5
name: platform_demo
description: 8-string platform, sim units, walls 300 mm apart and a 60 mm cylinder
nodes:
  - name: cable_gateway
    command: hx_cable_gateway
  - name: tension_solver
    command: hx_tension_solver
  - name: demo_environment
    command: hx_demo_environment
