#!/usr/bin/python3
"""A finger's stiffness from an experiment's condition: "soft" and "hard" trials.

For each trial of --trials (a list of conditions, in order), the script
answers every glove state (hx/glove/{glove}/state, 100 Hz) with a glove
command (hx/glove/{glove}/command) that makes one finger resist from a
target bend with the condition's stiffness, the other fingers free. After
each trial it prints one JSON line: the condition, the stiffness commanded,
and what the glove reported it applied (applied_stiffness of that finger).

It stands where the lookup service stands (run the glove alone:
config/deploy/glove_python.yaml):

    build/bin/hx launch config/deploy/glove_python.yaml &
    PYTHONPATH=build/python /usr/bin/python3 examples/python/glove_stiffness.py --trials soft,hard,hard,soft

The conditions and their stiffness (0 .. 1.5, the glove gateway's range)
are the CONDITIONS table below; a stiffness outside the range is refused
by hx before it reaches the glove (ValueError naming the finger).
"""
import argparse
import json
import time

import hx

CONDITIONS = {"soft": 0.3, "hard": 1.2}   # stiffness a, 0..1.5
FINGERS = ["thumb", "index", "middle", "ring", "little"]


def command_for(condition, finger, target):
    """The glove command of a trial: `finger` resists from `target` with the condition's stiffness."""
    fingers = [{"target": target, "stiffness": 0.0, "enabled": False} for _ in FINGERS]
    fingers[FINGERS.index(finger)] = {"target": target, "stiffness": CONDITIONS[condition], "enabled": True}
    return {"fingers": fingers}


def run_trial(states, commands, condition, finger, target, seconds):
    """Answers every glove state for `seconds`; returns what the glove applied."""
    command = command_for(condition, finger, target)
    applied = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        s = states.take(timeout=0.5)
        if s is None:
            continue
        commands.publish(dict(command, glove_state_seq=s.header.seq))
        applied.append(s.fingers[FINGERS.index(finger)].applied_stiffness)
    settled = applied[len(applied) // 2:]  # the second half: after the command reached the device
    return {"condition": condition, "finger": finger, "commanded_stiffness": CONDITIONS[condition],
            "applied_stiffness_max": max(applied) if applied else None,
            "applied_stiffness_mean": sum(settled) / len(settled) if settled else None, "states": len(applied)}


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--domain", type=int, default=None, help="DDS domain (default: $HX_DOMAIN, else 0)")
    a.add_argument("--glove", default="right", help="the glove's instance name (hx/glove/{glove}/...)")
    a.add_argument("--trials", default="soft,hard", help="conditions in order, e.g. soft,hard,hard,soft")
    a.add_argument("--trial-s", type=float, default=3.0, help="seconds per trial")
    a.add_argument("--finger", choices=FINGERS, default="index")
    a.add_argument("--target", type=float, default=0.2, help="bend (0 open .. 1 closed) where the finger resists")
    args = a.parse_args()
    trials = args.trials.split(",")
    for t in trials:
        if t not in CONDITIONS:
            a.error(f"unknown condition '{t}' in --trials (known: {', '.join(CONDITIONS)})")
    with hx.Lab(domain=args.domain, name="python_experiment") as lab:
        states = lab.subscribe(f"hx/glove/{args.glove}/state", queue=4)
        commands = lab.publisher(f"hx/glove/{args.glove}/command")
        for condition in trials:
            print(json.dumps(run_trial(states, commands, condition, args.finger, args.target, args.trial_s)),
                  flush=True)


if __name__ == "__main__":
    main()
