"""Recordings as arrays: an MCAP file of the recorder, decoded by hx's C++
MCAP reader and CDR decoder into numpy structured arrays or pandas
DataFrames, one per topic."""
import os
import warnings

import numpy as np

from . import _hx


class RecordingError(Exception):
    """A recording that cannot be opened or a topic it does not hold."""


class Recording:
    """An MCAP recording of hx (hx record, the recorder node).

    Recording(path) opens the file as `hx info` does: its topics, their
    message counts and the time span come from its summary, without
    decoding. A file left by a crash (no summary) is read by a scan, every
    complete chunk kept, as `hx recover` reads it, and a warning names the
    command that writes an indexed copy.

    Per topic, every message as a row: log_time_ns (the recorder's receive
    time), then each field of the type flattened into a column, nested
    structs joined by '.', fixed arrays indexed: header.seq,
    header.stamp_ns, header.source, tension_n[0] .. tension_n[7].
    Strings are object columns; a sequence (variable length) is an object
    column of lists.

        rec = hx.Recording("session.mcap")
        rec.topics                       # {"hx/cable/a/state": 40012, ...}
        a = rec.array("hx/cable/a/state")        # numpy structured array
        df = rec.dataframe("hx/cable/a/state")   # pandas DataFrame
        frames = rec.dataframes()                # every topic, one pass over the file
    """

    def __init__(self, path, force_scan=False):
        path = os.fspath(path)
        if not os.path.exists(path):
            raise RecordingError(f"hx: {path}: no such file")
        try:
            self._native = _hx._Recording(path, force_scan)
        except RuntimeError as e:
            raise RecordingError(f"hx: {e}") from None
        self.path = path
        self.summary = self._native.summary()
        self.recovered = not self._native.indexed
        if self.recovered and not force_scan:
            warnings.warn(
                f"{path} has no usable summary (not closed?): read by a scan, every complete chunk kept; "
                f"hx recover {path} -o FIXED.mcap writes an indexed copy", RuntimeWarning, stacklevel=2)

    @property
    def topics(self):
        """{topic: message count}, in the order of the file's channels (as hx info)."""
        out = {}
        for c in self.summary["channels"]:
            out[c["topic"]] = out.get(c["topic"], 0) + c["messages"]
        return out

    @property
    def types(self):
        """{topic: type name}, e.g. "hx::CableState"."""
        return {c["topic"]: c["type"] for c in self.summary["channels"]}

    @property
    def message_count(self):
        return self.summary["messages"]

    @property
    def start_ns(self):
        """Log time of the first message (ns, CLOCK_REALTIME)."""
        return self.summary["start_ns"]

    @property
    def end_ns(self):
        return self.summary["end_ns"]

    @property
    def duration_s(self):
        return (self.end_ns - self.start_ns) * 1e-9 if self.end_ns > self.start_ns else 0.0

    @property
    def diagnostics(self):
        """Every problem the reader found, as hx info prints them ("error at byte N: ...")."""
        return self._native.diagnostics()

    def _read(self, topics):
        try:
            tables = self._native.read(list(topics))
        except ValueError as e:
            raise RecordingError(f"hx: {self.path}: {e}") from None
        for topic, t in tables.items():
            if t["undecoded"]:
                warnings.warn(f"{topic}: {t['undecoded']} messages not decoded ({t['error']})",
                              RuntimeWarning, stacklevel=3)
        return tables

    @staticmethod
    def _structured(table):
        columns = [("log_time_ns", table["log_time_ns"])] + list(table["columns"])
        dtype = np.dtype([(name, array.dtype) for name, array in columns])
        out = np.empty(len(table["log_time_ns"]), dtype=dtype)
        for name, array in columns:
            out[name] = array
        return out

    @staticmethod
    def _frame(table):
        import pandas as pd
        columns = {"log_time_ns": table["log_time_ns"]}
        columns.update(table["columns"])
        return pd.DataFrame(columns, copy=False)

    def _one(self, topic):
        if not isinstance(topic, str):
            raise TypeError("topic must be a str, e.g. 'hx/cable/a/state'")
        return self._read([topic])[topic]

    def array(self, topic):
        """The messages of `topic` as a numpy structured array (one row each, in log-time order)."""
        return self._structured(self._one(topic))

    def dataframe(self, topic):
        """The messages of `topic` as a pandas DataFrame (one row each, in log-time order)."""
        return self._frame(self._one(topic))

    def arrays(self, topics=None):
        """{topic: structured array} for `topics` (default: every topic), decoded in one pass."""
        return {t: self._structured(v) for t, v in self._read(topics or []).items()}

    def dataframes(self, topics=None):
        """{topic: DataFrame} for `topics` (default: every topic), decoded in one pass."""
        return {t: self._frame(v) for t, v in self._read(topics or []).items()}

    def __repr__(self):
        return (f"<hx.Recording {self.path}: {self.message_count} messages, {len(self.topics)} topics, "
                f"{self.duration_s:.3f} s{', recovered by a scan' if self.recovered else ''}>")
