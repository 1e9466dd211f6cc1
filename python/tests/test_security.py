"""hx.Lab under DDS Security, against real processes: `hx security init|add`
make a lab's CAs and identities (docs/security.md), a secure simulated cable
gateway runs on DOMAIN_SECURE_LAB (173), and from Python
 - a Lab with the observer's identity discovers the gateway and takes its
   hx/cable/a/state samples;
 - a publisher of a topic the identity's role does not grant (the operator:
   hx/cable/a/command) raises ValueError naming the identity, its role and
   the topic, while its granted hx/replay/control is made; no command reaches
   a reader of hx/cable/a/command (the recorder's identity) or the gateway;
 - a subscription the role does not grant (the observer: hx/cable/a/command)
   raises ValueError;
 - a Lab without security discovers nothing of the secure lab and takes nothing.
Labels python and security (python/CMakeLists.txt)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import hx
from conftest import DOMAIN_SECURE_LAB, SOURCE, Node, make_security_dir, unsecured_env

DOMAIN = DOMAIN_SECURE_LAB


@pytest.fixture(scope="module")
def security_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("secure_lab") / "lab-security"
    return str(make_security_dir(folder, {"cable_gateway": "cable_gateway", "observer": "observer",
                                          "operator": "operator", "recorder": "recorder"}))


@pytest.fixture(scope="module")
def secure_gateway(security_dir, tmp_path_factory):
    """The simulated cable gateway alone, secure: every command it accepted would be an outsider's."""
    log = tmp_path_factory.mktemp("secure_gateway") / "gateway.log"
    gateway = Node("hx_cable_gateway", ["--config", os.path.join(SOURCE, "config/cable/gateway.yaml"), "--security",
                                        security_dir, "--log-level", "warn"], DOMAIN, log)
    yield gateway
    gateway.stop()


def take_state(lab, timeout=30.0):
    """The next hx/cable/a/state; the first one waits out the PKI-DH handshake."""
    return lab.subscribe("hx/cable/a/state").take(timeout=timeout)


def test_an_observer_lab_discovers_and_takes_the_secure_gateways_state(security_dir, secure_gateway):
    with hx.Lab(domain=DOMAIN, security=security_dir, identity="observer", name="python_observer") as lab:
        assert lab.identity == "observer"
        state = lab.subscribe("hx/cable/a/state")
        first = state.take(timeout=30.0)
        assert first is not None, secure_gateway.output()
        samples = [first] + [state.take(timeout=5.0) for _ in range(50)]
        assert all(s is not None for s in samples), secure_gateway.output()
        seqs = [s.header.seq for s in samples]
        assert seqs == sorted(set(seqs)), seqs
        assert all(np.all(np.isfinite(s.tension_n)) for s in samples)
        assert all(s.commands_accepted == 0 for s in samples)  # no solver: nobody may command it
        topics = lab.topics(wait=2.0)
        assert topics["hx/cable/a/state"]["writers"] == 1, topics
        assert topics["hx/cable/a/command"]["readers"] == 1, topics  # the gateway's, discovered


def test_publishing_a_topic_the_role_does_not_grant_raises_and_nothing_arrives(security_dir, secure_gateway):
    with hx.Lab(domain=DOMAIN, security=security_dir, identity="recorder", name="python_recorder") as witness:
        commands = witness.subscribe("hx/cable/a/command")  # the recorder's role reads every topic
        with hx.Lab(domain=DOMAIN, security=security_dir, identity="operator", name="python_operator") as lab:
            assert lab.identity == "operator"
            with pytest.raises(ValueError) as refused:
                lab.publisher("hx/cable/a/command")
            assert str(refused.value) == (f"hx: identity 'operator' in {security_dir} (role operator) may not publish "
                                          "hx/cable/a/command (hx security roles; docs/security.md)")
            control = lab.publisher("hx/replay/control")  # what the operator's role grants
            assert control.type == "hx::ReplayControl"
            assert commands.take(timeout=3.0) is None
            s = take_state(lab)
            assert s is not None, secure_gateway.output()
            assert s.commands_accepted == 0


def test_reading_a_topic_the_role_does_not_grant_raises(security_dir, secure_gateway):
    with hx.Lab(domain=DOMAIN, security=security_dir, identity="observer") as lab:
        with pytest.raises(ValueError) as refused:
            lab.subscribe("hx/cable/a/command")
        assert str(refused.value) == (f"hx: identity 'observer' in {security_dir} (role observer) may not read "
                                      "hx/cable/a/command (hx security roles; docs/security.md)")
        with pytest.raises(ValueError) as refused:
            lab.publisher("hx/cable/a/wrench_request")
        assert "(role observer) may not publish hx/cable/a/wrench_request" in str(refused.value)


def test_a_lab_without_security_sees_nothing_of_the_secure_lab(security_dir, secure_gateway):
    # Another process: security is process-wide, and this one has joined securely.
    script = (f"import json, hx\n"
              f"lab = hx.Lab(domain={DOMAIN}, name='python_outsider')\n"
              f"topics = lab.topics(wait=6.0)\n"
              f"s = lab.subscribe('hx/cable/a/state').take(timeout=4.0)\n"
              f"print(json.dumps({{'identity': lab.identity, 'topics': sorted(topics), 'sample': s is not None}}))\n")
    done = subprocess.run([sys.executable, "-c", script], env=unsecured_env(), capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    print("a Lab without security:", seen)
    assert seen["topics"] == [] and seen["sample"] is False, seen
    # The gateway still runs for the lab's own observer.
    with hx.Lab(domain=DOMAIN, security=security_dir, identity="observer") as lab:
        assert take_state(lab) is not None, secure_gateway.output()
