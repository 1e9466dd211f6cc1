"""hx bridge's publish path under DDS Security, against real processes (the
live view's page drives a replay this way: docs/live_view.md, deploy/replay-view):
 - a secure `hx replay --identity replay` of a short recording, and in front
   of it `hx bridge --security DIR --identity operator --allow-publish
   hx/replay/control` (DOMAIN_SECURE_REPLAY, 174); Foxglove's own client
   (tests/bridge_client/replay_control.mjs) builds hx::ReplayControl from the
   hx/replay/state channel's schema, as the page does, and publishes a pause:
   the replay acknowledges it, and `hx replay-control state --json` (as the
   operator) says paused at the acknowledged position, and nothing more is sent;
 - a bridge whose identity's role does not grant hx/replay/control (its own
   `bridge`, or an observer) stops at start, exit 2, naming the identity, its
   role and what it may not publish (DOMAIN_SECURE_REFUSED, 176).
Labels python, security and bridge (python/CMakeLists.txt)."""
import json
import shutil
import socket
import subprocess
import time

import pytest

from conftest import (BIN, DOMAIN_SECURE_RECORD, DOMAIN_SECURE_REFUSED, DOMAIN_SECURE_REPLAY, SOURCE, Launched, Node,
                      hx_command, make_security_dir, unsecured_env)

PORT = 18774  # the bridge's WebSocket port (18000 + its domain)
CLIENT = f"{SOURCE}/tests/bridge_client/replay_control.mjs"


@pytest.fixture(scope="module")
def security_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bridge_security") / "lab-security"
    return str(make_security_dir(folder, {"replay": "replay", "operator": "operator", "bridge": "bridge",
                                          "viewer": "observer"}))


@pytest.fixture(scope="module")
def short_recording(tmp_path_factory):
    """4 s of the platform loop (hx launch --record, without security)."""
    folder = tmp_path_factory.mktemp("bridge_security_recording")
    lab = Launched("config/deploy/platform_demo.yaml", DOMAIN_SECURE_RECORD, duration=4, record=folder,
                   log=folder / "launch.log")
    assert lab.wait(timeout=60) == 0, (folder / "launch.log").read_text()
    files = sorted(folder.glob("*.mcap"))
    assert len(files) == 1, list(folder.iterdir())
    return str(files[0])


def wait_listening(port, process, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        assert process.process.poll() is None, process.output()
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    pytest.fail(f"nothing listens on port {port} after {timeout} s:\n{process.output()}")


def replay_state(security_dir):
    done = subprocess.run(hx_command("replay-control", "state", "--json", "--domain", DOMAIN_SECURE_REPLAY,
                                     "--security", security_dir, "--identity", "operator"),
                          capture_output=True, text=True, timeout=60, env=unsecured_env())
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_foxglove_client_pauses_a_secure_replay_through_an_operator_bridge(security_dir, short_recording,
                                                                            tmp_path):
    node = shutil.which("node")
    assert node, "node (Node.js) is needed for Foxglove's client (deploy/install-deps --tests)"
    replay = Node("hx", ["replay", short_recording, "--loop", "--no-keys", "--rate", "0.5", "--domain",
                         DOMAIN_SECURE_REPLAY, "--security", security_dir, "--identity", "replay",
                         "--exclude", "hx/cable/a/command"], DOMAIN_SECURE_REPLAY, tmp_path / "replay.log")
    bridge = Node("hx_bridge", ["--port", PORT, "--address", "127.0.0.1", "--domain", DOMAIN_SECURE_REPLAY,
                                "--security", security_dir, "--identity", "operator", "--allow-publish",
                                "hx/replay/control", "--log-level", "info"], DOMAIN_SECURE_REPLAY,
                  tmp_path / "bridge.log")
    try:
        wait_listening(PORT, bridge)
        result_file = tmp_path / "client.json"
        client = subprocess.run([node, CLIENT, "--url", f"ws://127.0.0.1:{PORT}", "--result", result_file],
                                capture_output=True, text=True, timeout=90)
        logs = f"client: {client.stdout}{client.stderr}\nbridge:\n{bridge.output()}\nreplay:\n{replay.output()}"
        assert client.returncode == 0, logs
        result = json.loads(result_file.read_text())
        assert "clientPublish" in result["capabilities"], logs
        assert result["state_advertised"] and result["acknowledged"] and result["paused"] is True, logs
        assert [s for s in result["statuses"] if s["level"] == 2] == [], logs
        state = replay_state(security_dir)
        print("client:", result, "\nhx replay-control state:", state)
        assert state["paused"] is True, (state, result)
        assert state["position_s"] == pytest.approx(result["ack"]["position_s"], abs=1e-9), (state, result)
        assert state["sent"] == int(result["ack"]["sent"]), (state, result)
        time.sleep(1.0)
        assert replay_state(security_dir)["sent"] == state["sent"], "the paused replay went on sending"
        assert bridge.process.poll() is None and replay.process.poll() is None, logs
    finally:
        bridge.stop()
        replay.stop()


@pytest.mark.parametrize("identity,role,refused", [
    ("bridge", "bridge", "hx/replay/control"),
    ("viewer", "observer", "hx/diagnostics/status, hx/replay/control"),
])
def test_a_bridge_whose_role_does_not_grant_the_publish_topic_stops_at_start(security_dir, identity, role, refused):
    done = subprocess.run(hx_command("bridge", "--port", PORT + 2, "--domain", DOMAIN_SECURE_REFUSED, "--security",
                                     security_dir, "--identity", identity, "--allow-publish", "hx/replay/control",
                                     "--duration", "5"),
                          capture_output=True, text=True, timeout=60, env=unsecured_env())
    print(done.stderr)
    assert done.returncode == 2, done.stdout + done.stderr
    assert (f"hx_bridge: identity '{identity}' in {security_dir} (role {role}) may not publish {refused} "
            "(hx security roles; docs/security.md). Run it with an identity whose role grants them "
            "(--identity operator for --allow-publish hx/replay/control: hx security add DIR operator --role operator)"
            in done.stderr), done.stderr
    assert "serving ws://" not in done.stdout + done.stderr
