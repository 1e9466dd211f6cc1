"""The Python virtual wall (examples/python/virtual_wall.py) in the
platform's 1 kHz loop in place of the demo environment: the cable gateway,
the tension solver and the script as three processes; the solver renders
the script's requests (its commands name them) and the simulated hand
presses the walls. And the glove script sets a finger's stiffness per trial."""
import json
import os
import subprocess
import sys

import pytest

import hx
from conftest import DOMAIN_GLOVE, DOMAIN_WALL, SOURCE, Launched, wait_for_topic


def run_script(name, *args, timeout=60):
    env = dict(os.environ)
    return subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", name), *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture
def platform_without_environment(tmp_path):
    subprocess.run(["fastdds", "shm", "clean"], capture_output=True)
    lab = Launched("config/deploy/platform_python.yaml", DOMAIN_WALL, log=tmp_path / "launch.log")
    yield lab
    lab.stop()


def test_the_python_wall_answers_the_effector_and_the_platform_renders_it(platform_without_environment):
    with hx.Lab(domain=DOMAIN_WALL, name="wall_test") as lab:
        wait_for_topic(lab, "hx/cable/a/effector")
        commands = lab.subscribe("hx/cable/a/command", queue=20000)
        truth = lab.subscribe("hx/cable/a/sim_truth", queue=20000)
        result = run_script("virtual_wall.py", "--domain", DOMAIN_WALL, "--duration", 8)
        assert result.returncode == 0, result.stderr
        summary = json.loads(result.stdout.strip().splitlines()[-1])
        assert summary["answered"] > 0 and summary["scene"] == "wall"
        assert summary["contact_cycles"] > 0, summary  # the hand reached a wall
        rendered = [c for c in commands.take_all() if c.wrench_seq > 0]
        assert rendered, "no command rendered a wrench request"
        assert any(c.wrench_fresh for c in rendered)
        felt = [abs(t.felt_force_n.x) + abs(t.felt_force_n.y) + abs(t.felt_force_n.z) for t in truth.take_all()]
        assert felt and max(felt) > 1.0  # the simulated hand felt the walls' push


def test_the_spring_and_bad_options(platform_without_environment):
    with hx.Lab(domain=DOMAIN_WALL, name="spring_test") as lab:
        wait_for_topic(lab, "hx/cable/a/effector")
    result = run_script("virtual_wall.py", "--domain", DOMAIN_WALL, "--scene", "spring", "--duration", 3)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout.strip().splitlines()[-1])["answered"] > 0
    bad = run_script("virtual_wall.py", "--domain", DOMAIN_WALL, "--scene", "cube", "--duration", 1)
    assert bad.returncode != 0 and "invalid choice: 'cube'" in bad.stderr
    bad = run_script("virtual_wall.py", "--domain", DOMAIN_WALL, "--scene", "spring", "--stiffness", "nan", "--duration", 2)
    assert bad.returncode != 0 and "nan is not a finite number" in bad.stderr


def test_the_glove_takes_each_trials_stiffness(tmp_path):
    subprocess.run(["fastdds", "shm", "clean"], capture_output=True)
    lab = Launched("config/deploy/glove_python.yaml", DOMAIN_GLOVE, log=tmp_path / "launch.log")
    try:
        result = run_script("glove_stiffness.py", "--domain", DOMAIN_GLOVE, "--trials", "soft,hard", "--trial-s", 2)
    finally:
        lab.stop()
    assert result.returncode == 0, result.stderr
    trials = [json.loads(line) for line in result.stdout.strip().splitlines()]
    assert [t["condition"] for t in trials] == ["soft", "hard"]
    soft, hard = trials
    assert soft["commanded_stiffness"] == 0.3 and hard["commanded_stiffness"] == 1.2
    # What the glove reports it applied, once the command reached it:
    assert soft["applied_stiffness_max"] == pytest.approx(0.3)
    assert hard["applied_stiffness_max"] == pytest.approx(1.2)
    bad = run_script("glove_stiffness.py", "--domain", DOMAIN_GLOVE, "--trials", "soft,squishy", "--trial-s", 1)
    assert bad.returncode != 0 and "squishy" in bad.stderr
