"""hx in Python: recordings as arrays, live topics of a lab, and experiment
logic in the platform's 1 kHz loop. See docs/python.md.

    import hx
    rec = hx.Recording("session.mcap")
    df = rec.dataframe("hx/cable/a/state")      # log_time_ns, header.seq, tension_n[3], ...

    lab = hx.Lab(domain=7)
    for s in lab.subscribe("hx/cable/a/state", timeout=2.0):
        print(s.header.seq, s.tension_n)
    hx.status(domain=7)                          # as hx status --json, and the topics found
"""
from .live import HxError, Lab, Publisher, Sample, Subscription, contract, status
from .recording import Recording, RecordingError

__all__ = ["Recording", "RecordingError", "Lab", "Subscription", "Publisher", "Sample", "HxError", "contract",
           "status"]
