"""Fixtures of the hx Python tests: real processes of the build tree
(HX_BINARY_DIR/bin), each lab on its own DDS domain (160-164, given to
these tests: tests/CMakeLists.txt). ctest sets HX_BINARY_DIR, HX_SOURCE_DIR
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


def hx_command(*args):
    return [os.path.join(BIN, "hx"), *map(str, args)]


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
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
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
