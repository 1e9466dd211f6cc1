"""Fixtures of the hx Python tests: real processes of the build tree
(HX_BINARY_DIR/bin), each lab on its own DDS domain (160-164 and, under
DDS Security, 173-176, given to these tests: tests/CMakeLists.txt). ctest sets HX_BINARY_DIR, HX_SOURCE_DIR
and PYTHONPATH (python/CMakeLists.txt)."""
import os
import signal
import subprocess
import time

import pytest

SOURCE = os.environ.get("HX_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BUILD = os.environ.get("HX_BINARY_DIR", os.path.join(SOURCE, "build"))
BIN = os.path.join(BUILD, "bin")

# The domains of these tests.
DOMAIN_RECORDING = 160
DOMAIN_LIVE = 161
DOMAIN_WALL = 162
DOMAIN_GLOVE = 163
DOMAIN_DOCS = 164
DOMAIN_SECURE_LAB = 173      # test_security.py: a secure cable gateway
DOMAIN_SECURE_REPLAY = 174   # test_bridge_security.py: a secure hx replay and hx bridge
DOMAIN_SECURE_RECORD = 175   # test_bridge_security.py: the recording it replays
DOMAIN_SECURE_REFUSED = 176  # test_bridge_security.py: a bridge whose identity lacks the grant


def hx_command(*args):
    return [os.path.join(BIN, "hx"), *map(str, args)]


def make_security_dir(folder, identities):
    """`hx security init folder`, then `hx security add folder NAME --role ROLE`
    for each of `identities` ({name: role}), as a lab makes them (docs/security.md)."""
    runs = [["init", folder]] + [["add", folder, name, "--role", role] for name, role in identities.items()]
    for args in runs:
        done = subprocess.run(hx_command("security", *args), capture_output=True, text=True)
        assert done.returncode == 0, f"hx security {' '.join(map(str, args))}: {done.stdout}{done.stderr}"
    return folder


def unsecured_env():
    """This process's environment without DDS Security: a Lab made before sets it process-wide."""
    return {k: v for k, v in os.environ.items() if not k.startswith("HX_SECURITY_")}


def interrupt(process):
    """SIGINT, as Ctrl-C would, then at most 20 s for it to end (killed after)."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


class Node:
    """build/bin/PROGRAM args on `domain` (HX_DOMAIN), output to `log`; stop() sends SIGINT and waits."""

    def __init__(self, program, args, domain, log, env=None):
        self.log_path = log
        self.log = open(log, "w")
        env = dict(env or unsecured_env(), HX_DOMAIN=str(domain))
        self.process = subprocess.Popen([os.path.join(BIN, program), *map(str, args)], stdout=self.log,
                                        stderr=subprocess.STDOUT, env=env)

    def output(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def stop(self):
        interrupt(self.process)
        self.log.close()


class Launched:
    """`hx launch FILE` as a process; stop() sends SIGINT and waits."""

    def __init__(self, deployment, domain, duration=0, record=None, log=None):
        args = ["launch", os.path.join(SOURCE, deployment), "--domain", domain]
        if duration:
            args += ["--duration", duration]
        if record:
            args += ["--record", record]
        self.log = open(log, "w") if log else subprocess.DEVNULL
        self.process = subprocess.Popen(hx_command(*args), stdout=self.log, stderr=subprocess.STDOUT)

    def wait(self, timeout):
        return self.process.wait(timeout=timeout)

    def stop(self):
        interrupt(self.process)
        if self.log is not subprocess.DEVNULL:
            self.log.close()


def wait_for_topic(lab, topic, timeout=20.0):
    """Waits until some participant writes `topic`; fails the test after `timeout` s."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        t = lab.topics(0.2)
        if topic in t and t[topic]["writers"] > 0:
            return
    pytest.fail(f"no writer of {topic} within {timeout} s")


@pytest.fixture(scope="session")
def recording(tmp_path_factory):
    """A 6 s recording of the platform loop (hx launch --record), made once."""
    folder = tmp_path_factory.mktemp("recording")
    subprocess.run(["fastdds", "shm", "clean"], capture_output=True)
    lab = Launched("config/deploy/platform_demo.yaml", DOMAIN_RECORDING, duration=6, record=folder,
                   log=folder / "launch.log")
    assert lab.wait(timeout=60) == 0, (folder / "launch.log").read_text()
    files = sorted(folder.glob("*.mcap"))
    assert len(files) == 1, list(folder.iterdir())
    return files[0]


@pytest.fixture(scope="module")
def platform_lab(tmp_path_factory):
    """The platform loop with the C++ demo environment on DOMAIN_LIVE, until the module's tests end."""
    folder = tmp_path_factory.mktemp("live")
    lab = Launched("config/deploy/platform_demo.yaml", DOMAIN_LIVE, log=folder / "launch.log")
    yield lab
    lab.stop()
