"""hx in Python: recordings as arrays, live topics of a lab, and a Python
environment in the platform's 1 kHz loop. See docs/python.md.

    import hx
    rec = hx.Recording("session.mcap")
    rec.topics                      # {"hx/cable/a/state": 40012, ...}
    df = rec.dataframe("hx/cable/a/state")   # log_time_ns, header.seq, tension_n[3], ...
"""
from .recording import Recording, RecordingError

__all__ = ["Recording", "RecordingError"]
