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
import os as _os

# The C++ half finds config/ (the DDS profiles, the platform geometry of
# the publish checks) relative to the executable, /usr/bin/python3: right
# for the installed package (/usr/share/hx/config). From the build tree
# (build/python/hx) it is build/share/hx/config, which the build links to
# the source's config/ (cmake/HxInstall.cmake).
_build_config = _os.path.join(_os.path.dirname(__file__), "..", "..", "share", "hx", "config")
if not _os.environ.get("HX_CONFIG_DIR") and _os.path.isdir(_build_config) and \
        _os.path.isfile(_os.path.join(_os.path.dirname(__file__), "..", "..", "CMakeCache.txt")):
    _os.environ["HX_CONFIG_DIR"] = _os.path.normpath(_build_config)

from .live import HxError, Lab, Publisher, Sample, Subscription, contract, status
from .recording import Recording, RecordingError

__all__ = ["Recording", "RecordingError", "Lab", "Subscription", "Publisher", "Sample", "HxError", "contract",
           "status"]
