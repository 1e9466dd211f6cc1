"""import hx against a running lab (the platform loop with the C++ demo
environment, started by the fixture): discovery, samples by topic name as
objects with the IDL's fields, the three ways to read, publishing with the
registry's QoS and every field checked (a NaN is refused and nothing
reaches the wire), hx.status() as hx status --json, and wrong names."""
import json
import math
import subprocess
import sys
import threading

import numpy as np
import pytest

import hx
from conftest import DOMAIN_LIVE, hx_command, wait_for_topic


@pytest.fixture(scope="module")
def lab(platform_lab):
    with hx.Lab(domain=DOMAIN_LIVE, name="python_test") as lab:
        wait_for_topic(lab, "hx/cable/a/effector")
        yield lab


def test_topics_lists_the_lab(lab):
    topics = lab.topics(0.5)
    assert topics["hx/cable/a/state"]["type"] == "hx::CableState"
    assert topics["hx/cable/a/state"]["writers"] >= 1
    assert "hx/cable/a/wrench_request" in topics


def test_take_gives_the_idl_fields(lab):
    sub = lab.subscribe("hx/cable/a/state")
    s = sub.take(timeout=10)
    assert s is not None
    assert s.header.source == "cable_gateway" and s.header.seq > 0
    assert isinstance(s.tension_n, np.ndarray) and s.tension_n.shape == (8,)
    assert s["tension_n"] is s.tension_n
    assert s.receive_ns > 0
    with pytest.raises(AttributeError, match="no field 'tension'"):
        s.tension
    e = lab.subscribe("hx/cable/a/effector").take(timeout=10)
    assert set(e.platform_from_effector.position) == {"x", "y", "z"}
    sub.close()


def test_iterator_stops_after_its_timeout_and_batch_is_a_structured_array(lab):
    sub = lab.subscribe("hx/cable/a/effector", timeout=2.0, history=200)
    seqs = []
    for s in sub:
        seqs.append(s.header.seq)
        if len(seqs) == 50:
            break
    assert seqs == sorted(seqs)
    batch = sub.newest(100)
    assert batch.dtype.names[:3] == ("receive_ns", "header.seq", "header.stamp_ns")
    assert 0 < len(batch) <= 100
    assert "platform_from_effector.orientation.w" in batch.dtype.names
    assert (np.diff(batch["header.seq"].astype(np.int64)) > 0).all()
    quiet = lab.subscribe("hx/cable/q/effector", timeout=0.3)  # a platform nobody runs
    assert list(quiet) == []
    assert quiet.take(timeout=0.1) is None


def test_callback_runs_for_each_sample(lab):
    got = []
    done = threading.Event()

    def on_state(s):
        got.append(s.header.seq)
        if len(got) >= 20:
            done.set()

    sub = lab.subscribe("hx/cable/a/state", callback=on_state)
    assert done.wait(timeout=10)
    sub.close()
    assert got == sorted(got)
    assert sub.dropped >= 0  # still readable once closed


def test_a_direct_callback_runs_in_the_middleware_thread_and_survives_its_errors(lab, monkeypatch):
    got, threads, reported = [], set(), []
    monkeypatch.setattr(sys, "unraisablehook", lambda u: reported.append(str(u.exc_value)))  # Python prints it there
    done = threading.Event()

    def on_state(s):
        threads.add(threading.current_thread().name)
        got.append(s.header.seq)
        if len(got) == 5:
            raise RuntimeError("a bad callback")  # printed and counted; the next sample still comes
        if len(got) >= 40:
            done.set()

    sub = lab.subscribe("hx/cable/a/state", callback=on_state, direct=True)
    assert done.wait(timeout=10)
    assert sub.callback_errors == 1
    sub.close()
    count = len(got)
    assert got == sorted(got) and len(set(got)) == len(got)
    assert threading.main_thread().name not in threads  # not the script's thread
    assert reported == ["a bad callback"]
    threading.Event().wait(0.3)
    assert len(got) == count  # closed: no call after close()
    with pytest.raises(ValueError, match="direct=True needs a callback"):
        lab.subscribe("hx/cable/a/state", direct=True)


def test_publish_is_received_with_every_field(lab):
    sub = lab.subscribe("hx/cable/z/wrench_request")  # platform z: nobody else writes it
    pub = lab.publisher("hx/cable/z/wrench_request")
    assert pub.wait_for_readers(1, timeout=10)
    seq = pub.publish({"effector_seq": 42, "force_n": {"x": 1.5, "z": -2.0}, "grasp_enabled": True})
    s = sub.take(timeout=5)
    assert s is not None
    assert (s.header.seq, s.effector_seq, s.force_n.x, s.force_n.y, s.force_n.z) == (seq, 42, 1.5, 0.0, -2.0)
    assert s.header.source == "python_test" and s.grasp_enabled is True
    pub.publish(effector_seq=43, moment_nm={"y": 0.25})  # keyword form
    assert sub.take(timeout=5).moment_nm.y == 0.25


def test_a_nan_or_out_of_range_value_raises_and_nothing_reaches_the_wire(lab):
    sub = lab.subscribe("hx/cable/z/wrench_request")
    pub = lab.publisher("hx/cable/z/wrench_request")
    assert pub.wait_for_readers(1, timeout=10)
    with pytest.raises(ValueError, match=r"force_n\.y: nan is not a finite number \(nothing published\)"):
        pub.publish({"force_n": {"y": math.nan}})
    with pytest.raises(ValueError, match=r"force_n\.x: out of the range the tension solver accepts"):
        pub.publish({"force_n": {"x": 1e6}})
    with pytest.raises(ValueError, match=r"grasp_stop\.radius_m: inf is not a finite number"):
        pub.publish({"grasp_stop": {"active": True, "radius_m": math.inf}})
    with pytest.raises(ValueError, match=r"hx::WrenchRequest has no field 'forces'"):
        pub.publish({"forces": {"x": 1.0}})
    with pytest.raises(ValueError, match=r"effector_seq: -1 is out of range"):
        pub.publish({"effector_seq": -1})
    with pytest.raises(TypeError, match="force_n.x: a object is not a field value"):
        pub.publish({"force_n": {"x": object()}})
    glove = lab.publisher("hx/glove/zz/command")
    with pytest.raises(ValueError, match=r"fingers\[1\]\.stiffness: out of the range the glove gateway accepts"):
        glove.publish({"fingers": [{"stiffness": 0.5}, {"stiffness": 9.0}, {}, {}, {}]})
    with pytest.raises(ValueError, match=r"fingers: 2 values for an array of 5"):
        glove.publish({"fingers": [{}, {}]})
    assert sub.take(timeout=1.0) is None  # none of them was written
    pub.publish({"force_n": {"x": 2.0}})
    assert sub.take(timeout=5).force_n.x == 2.0


def test_wrong_topic_names_are_clear_errors(lab):
    with pytest.raises(ValueError, match=r"'hx/cable/a/stat' is not a topic of the hx contract"):
        lab.subscribe("hx/cable/a/stat")
    with pytest.raises(ValueError, match=r"is a pattern: name the device, e\.g\. hx/cable/a/state"):
        lab.subscribe("hx/cable/{platform}/state")
    with pytest.raises(ValueError, match="not a topic of the hx contract"):
        lab.publisher("cable/a/wrench")
    with pytest.raises(ValueError, match="domain 999"):
        hx.Lab(domain=999)
    names = [t["name"] for t in hx.contract()]
    assert "hx/cable/{platform}/state" in names


def test_every_type_of_the_contract_has_typed_endpoints():  # data sharing with the components (endpoints.h)
    from hx import _hx
    assert {t["type"] for t in hx.contract()} <= set(_hx._typed_types())


def test_status_is_that_of_hx_status_json(lab):
    mine = {c["component"]: c for c in lab.status(timeout=3.0)}
    cli = subprocess.run(hx_command("status", "--domain", DOMAIN_LIVE, "--json"), capture_output=True, text=True)
    theirs = {c["component"]: c for c in json.loads(cli.stdout)}
    assert {"cable_gateway", "tension_solver", "demo_environment"} <= set(mine)
    assert set(mine) == set(theirs)
    for name, c in mine.items():
        assert set(c) == set(theirs[name]), name
        assert set(c["values"]) == set(theirs[name]["values"]), name
    assert "answer_latency_p50_us" in mine["cable_gateway"]["values"]
    everything = hx.status(domain=DOMAIN_LIVE, timeout=2.0)
    assert "hx/cable/a/state" in everything["topics"]
    assert {c["component"] for c in everything["components"]} == set(mine)
