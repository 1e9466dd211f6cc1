#!/usr/bin/python3
"""A virtual environment written in Python, in the platform's 1 kHz loop.

It does what hx_demo_environment does, in its place: for every effector
estimate (hx/cable/{platform}/effector) it answers a wrench request
(hx/cable/{platform}/wrench_request) naming that estimate's seq, and the
tension solver renders it on the strings. Two scenes:

  wall    the demo environment's frame of walls 300 mm apart (a cube of
          half width 0.15 m about the platform's centre, god-object proxy,
          spring-damper, pushing only, 30 N at most)
  spring  a spring-damper pulling the hand to an anchor point

Run it beside the platform without the demo environment, e.g.

    build/bin/hx launch config/deploy/platform_python.yaml &
    PYTHONPATH=build/python /usr/bin/python3 examples/python/virtual_wall.py --duration 30

The simulated hand (the cable gateway's mocap-driven hand) then presses the
walls. At the end (or Ctrl-C) it prints what it answered as one JSON line.
docs/python.md explains it step by step; bench/python_env.sh measures it
beside the C++ environment.
"""
import argparse
import json
import math
import signal
import time

import hx


def wall_force(p, v, radius, half_width=0.150, stiffness=15000.0, damping=20.0, limit=30.0):
    """The force of a cube of walls (centre 0, `half_width` m) on a sphere
    of `radius` m at `p` moving at `v`: as components/demo_env's
    compute_wrench (the proxy is p projected into the cube shrunk by the
    radius; per axis k * depth plus damping on the approach; a wall only
    pushes). Returns ((fx, fy, fz), in_contact)."""
    half = max(half_width - radius, 0.0)
    force = [0.0, 0.0, 0.0]
    contact = False
    for k in range(3):
        proxy = min(max(p[k], -half), half)
        depth = proxy - p[k]  # > 0: pushed back along +k
        if depth == 0.0:
            continue
        contact = True
        normal = 1.0 if depth > 0.0 else -1.0
        approach_speed = -v[k] * normal
        f = stiffness * depth + normal * damping * approach_speed
        force[k] = f if f * normal > 0.0 else 0.0
    return _limited(force, limit), contact


def spring_force(p, v, anchor=(0.0, 0.0, 0.0), stiffness=200.0, damping=5.0, limit=30.0):
    """A spring-damper to `anchor` (N/m, N s/m), at most `limit` N."""
    force = [-stiffness * (p[k] - anchor[k]) - damping * v[k] for k in range(3)]
    return _limited(force, limit), True


def _limited(force, limit):
    norm = math.sqrt(sum(f * f for f in force))
    if norm > limit:
        force = [f * limit / norm for f in force]
    return force


def parse_args():
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--domain", type=int, default=None, help="DDS domain (default: $HX_DOMAIN, else 0)")
    a.add_argument("--platform", default="a", help="the platform's instance name (hx/cable/{platform}/...)")
    a.add_argument("--scene", choices=["wall", "spring"], default="wall")
    a.add_argument("--stiffness", type=float, default=None, help="N/m (wall 15000, spring 200)")
    a.add_argument("--duration", type=float, default=0.0, help="seconds to run (0: until Ctrl-C)")
    a.add_argument("--callback", action="store_true",
                   help="answer in the subscription's callback thread instead of taking in the main thread")
    a.add_argument("--direct", action="store_true",
                   help="answer in the middleware's listener thread (a direct callback: the lowest latency)")
    a.add_argument("--security", default=None, help="DDS Security directory (as hx --security)")
    a.add_argument("--identity", default=None, help="identity in it (a role that may write the wrench request)")
    return a.parse_args()


def main():
    args = parse_args()
    lab = hx.Lab(domain=args.domain, security=args.security, identity=args.identity, name="python_env")
    wrench = lab.publisher(f"hx/cable/{args.platform}/wrench_request")
    stop = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    options = {} if args.stiffness is None else {"stiffness": args.stiffness}
    counts = {"answered": 0, "contact": 0}
    work_us, publish_us = [], []  # per answer: all of it, and the publish alone (encode, check, write)

    def answer(e):
        """One wrench request for the effector estimate `e`."""
        if e.status != 0:  # the kinematics did not converge
            return
        start = time.perf_counter()
        pose = e.platform_from_effector.position
        p = (pose.x, pose.y, pose.z)
        v = (e.linear_velocity.x, e.linear_velocity.y, e.linear_velocity.z)
        if args.scene == "wall":
            force, contact = wall_force(p, v, e.grasp_radius_m, **options)
        else:
            force, contact = spring_force(p, v, **options)
        computed = time.perf_counter()
        wrench.publish({
            "header": {"stamp_ns": e.header.stamp_ns},  # the estimate's acquisition time, as the C++ environment
            "effector_seq": e.header.seq,
            "force_n": {"x": force[0], "y": force[1], "z": force[2]},
        })
        done = time.perf_counter()
        work_us.append((done - start) * 1e6)
        publish_us.append((done - computed) * 1e6)
        counts["answered"] += 1
        counts["contact"] += contact

    end = time.monotonic() + args.duration if args.duration > 0 else math.inf
    if args.callback or args.direct:
        effector = lab.subscribe(f"hx/cable/{args.platform}/effector", queue=8, history=1, callback=answer,
                                 direct=args.direct)
        while not stop and time.monotonic() < end:
            time.sleep(0.05)
        effector.close()
    else:
        effector = lab.subscribe(f"hx/cable/{args.platform}/effector", queue=8, history=1)
        while not stop and time.monotonic() < end:
            e = effector.take(timeout=0.2)
            if e is not None:
                answer(e)
    answered, contact_cycles = counts["answered"], counts["contact"]
    work_us.sort()
    publish_us.sort()
    pick = lambda q, xs=work_us: round(xs[int(q * (len(xs) - 1))], 1) if xs else None
    print(json.dumps({"scene": args.scene, "callback": args.callback, "direct": args.direct, "answered": answered, "contact_cycles": contact_cycles,
                      "dropped": effector.dropped, "python_work_p50_us": pick(0.5),
                      "python_work_p99_us": pick(0.99), "publish_p50_us": pick(0.5, publish_us),
                      "publish_p99_us": pick(0.99, publish_us)}), flush=True)
    lab.close()


if __name__ == "__main__":
    main()
