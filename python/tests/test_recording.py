"""hx.Recording and hx export against a recording made by the recorder of a
real lab (the session fixture): the same counts as hx info, the columns of
the IDL flattened, the same values as the CSV export, a crashed file read by
a scan with the hx recover hint, and clear errors for bad input."""
import json
import shutil
import subprocess
import warnings

import numpy as np
import pandas as pd
import pytest

import hx
from conftest import hx_command


def hx_info(path):
    out = subprocess.run(hx_command("info", path, "--json"), capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def test_topics_and_counts_are_those_of_hx_info(recording):
    rec = hx.Recording(recording)
    info = hx_info(recording)
    assert rec.message_count == info["messages"]
    counts = {}
    for t in info["topics"]:
        counts[t["topic"]] = counts.get(t["topic"], 0) + t["messages"]
    assert rec.topics == counts
    assert rec.types["hx/cable/a/state"] == "hx::CableState"
    assert not rec.recovered
    assert rec.duration_s == pytest.approx(info["duration_s"], abs=1e-3)
    assert (rec.start_ns, rec.end_ns) == (info["start_ns"], info["end_ns"])


def test_every_message_decodes_into_flat_columns(recording):
    rec = hx.Recording(recording)
    frames = rec.dataframes()
    assert set(frames) == set(rec.topics)
    for topic, frame in frames.items():
        assert len(frame) == rec.topics[topic], topic
    state = frames["hx/cable/a/state"]
    assert list(state.columns[:4]) == ["log_time_ns", "header.seq", "header.stamp_ns", "header.source"]
    assert [f"tension_n[{i}]" for i in range(8)] == [c for c in state.columns if c.startswith("tension_n")]
    assert state["tension_n[3]"].dtype == np.float64
    assert state["header.seq"].dtype == np.uint64
    assert state["unit_status[0]"].dtype == np.uint8
    assert (np.diff(state["log_time_ns"].to_numpy().astype(np.int64)) >= 0).all()  # log-time order
    assert (state["header.source"] == "cable_gateway").all()
    assert state["header.seq"].is_monotonic_increasing  # one writer
    command = frames["hx/cable/a/command"]
    assert command["grasp_stop.active"].dtype == np.bool_  # a nested struct's boolean
    assert (command["cable_state_seq"] > 0).all()


def test_structured_array_has_the_dataframe_columns(recording):
    rec = hx.Recording(recording)
    array = rec.array("hx/cable/a/effector")
    frame = rec.dataframe("hx/cable/a/effector")
    assert list(array.dtype.names) == list(frame.columns)
    np.testing.assert_array_equal(array["platform_from_effector.position.z"],
                                  frame["platform_from_effector.position.z"].to_numpy())
    assert len(rec.arrays(["hx/cable/a/effector"])["hx/cable/a/effector"]) == len(array)


def test_csv_export_has_the_same_columns_and_values(recording, tmp_path):
    out = subprocess.run(hx_command("export", recording, "--csv", tmp_path), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    rec = hx.Recording(recording)
    assert sorted(p.name for p in tmp_path.glob("*.csv")) == sorted(
        t.replace("/", "_") + ".csv" for t in rec.topics)
    for topic in ("hx/cable/a/state", "hx/cable/a/wrench_request", "hx/diagnostics/status"):
        csv = pd.read_csv(tmp_path / (topic.replace("/", "_") + ".csv"), float_precision="round_trip",
                          keep_default_na=False)
        frame = rec.dataframe(topic)
        assert list(csv.columns) == list(frame.columns)
        for column in frame.columns:
            if frame[column].dtype == object:
                continue  # texts and sequences: compared below
            np.testing.assert_array_equal(csv[column].to_numpy(), frame[column].to_numpy().astype(csv[column].dtype),
                                          err_msg=f"{topic} {column}")
    status = pd.read_csv(tmp_path / "hx_diagnostics_status.csv", keep_default_na=False)
    assert set(status["name"]) == set(rec.dataframe("hx/diagnostics/status")["name"])
    values = json.loads(status["values"].iloc[-1])
    assert all("name" in v and "value" in v for v in values)


def test_a_crashed_recording_is_read_by_a_scan_and_names_hx_recover(recording, tmp_path):
    crashed = tmp_path / "crashed.mcap"
    data = recording.read_bytes()
    crashed.write_bytes(data[: len(data) * 3 // 4])  # no summary, no footer: as a killed recorder leaves it
    with pytest.warns(RuntimeWarning, match=r"hx recover .*crashed.mcap -o FIXED.mcap"):
        rec = hx.Recording(crashed)
    assert rec.recovered
    frame = rec.dataframe("hx/cable/a/state")
    full = hx.Recording(recording).dataframe("hx/cable/a/state")
    assert 0 < len(frame) < len(full)
    np.testing.assert_array_equal(frame["header.seq"].to_numpy(), full["header.seq"].to_numpy()[: len(frame)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hx.Recording(crashed, force_scan=True)  # asked for: no warning


def test_bad_input_is_a_clear_error(recording, tmp_path):
    with pytest.raises(hx.RecordingError, match="no such file"):
        hx.Recording(tmp_path / "nope.mcap")
    rec = hx.Recording(recording)
    with pytest.raises(hx.RecordingError, match=r"no topic 'hx/cable/a/stat' \(it has: .*hx/cable/a/state"):
        rec.dataframe("hx/cable/a/stat")
    with pytest.raises(TypeError):
        rec.array(3)
    garbage = tmp_path / "garbage.mcap"
    garbage.write_bytes(b"not an mcap file at all" * 10)
    with pytest.warns(RuntimeWarning):
        g = hx.Recording(garbage)
    assert g.message_count == 0 and g.diagnostics
    out = subprocess.run(hx_command("export", tmp_path / "nope.mcap", "--csv", tmp_path / "x"), capture_output=True,
                         text=True)
    assert out.returncode == 2 and "hx export:" in out.stderr
