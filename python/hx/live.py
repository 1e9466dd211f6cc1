"""Live topics: a participant of the lab, subscriptions and publishers of any
topic of the hx contract by name, and the lab's status."""
import os
import threading
import time

import numpy as np

from . import _hx


class HxError(RuntimeError):
    """A lab that cannot be joined, or a write the middleware refused."""


class Sample(dict):
    """A decoded sample: a dict of the IDL's field names, readable as
    attributes too (s.header.seq, s.platform_from_effector.position.z).
    Fixed arrays are numpy arrays (s.tension_n[3]). receive_ns is when this
    participant received it (CLOCK_REALTIME ns)."""

    __slots__ = ("receive_ns",)

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(f"the sample has no field '{name}' (its fields: {', '.join(self)})") from None


_hx._set_struct_type(Sample)  # decoded structs are Samples, made in C++


def _sample(taken):
    s, receive_ns = taken
    s.receive_ns = receive_ns
    return s


def contract():
    """Every topic of the hx contract: [{"name", "type", "qos", "writers", "summary"}]
    (hx topics --contract). Device topics are patterns: hx/cable/{platform}/state."""
    return _hx.contract()


def _columns_array(first_name, first, columns):
    columns = [(first_name, first)] + list(columns)
    out = np.empty(len(first), dtype=np.dtype([(n, a.dtype) for n, a in columns]))
    for n, a in columns:
        out[n] = a
    return out


class Subscription:
    """The samples of one topic, oldest first. Made by Lab.subscribe.

    take(timeout) waits for the next sample (None after `timeout` s);
    iterating yields samples until none came for the subscription's
    timeout; newest(n) is a numpy structured array of the newest n samples
    received (whether taken or not). With a callback, a thread of this
    subscription calls it for each sample; close() stops it. With
    direct=True the middleware's own listener thread calls it instead (one
    thread hand-off less: the lowest latency, for a 1 kHz answer); it must
    be quick, for it holds up that thread's other topics meanwhile.

    The wait happens in C++ with the GIL released, so other Python threads
    run meanwhile; the samples are taken in the caller's thread, and only a
    direct callback runs in a middleware thread."""

    def __init__(self, lab, topic, queue, history, timeout, callback, direct=False):
        self._native = _hx._Subscription(lab._native, topic, queue, history)
        self.topic = topic
        self.type = self._native.type
        self.timeout = timeout
        self._thread = None
        self._stop = threading.Event()
        self._direct = bool(direct)
        if self._direct and callback is None:
            raise ValueError("hx: direct=True needs a callback")
        if self._direct:
            self._native.listen(lambda taken: callback(_sample(taken)))
        elif callback is not None:
            self._thread = threading.Thread(target=self._dispatch, args=(callback,), daemon=True,
                                            name=f"hx {topic}")
            self._thread.start()

    def _dispatch(self, callback):
        while not self._stop.is_set():
            taken = self._native.take(0.1)
            if taken is not None:
                callback(_sample(taken))

    def take(self, timeout=None):
        """The next sample, or None when none came within `timeout` s (default: the subscription's)."""
        taken = self._native.take(self.timeout if timeout is None else timeout)
        return None if taken is None else _sample(taken)

    def take_all(self):
        """Every sample received and not yet taken, oldest first (no wait)."""
        return [_sample(t) for t in self._native.take_all()]

    def __iter__(self):
        while True:
            s = self.take()
            if s is None:
                return
            yield s

    def newest(self, n):
        """The newest `n` samples received, as a numpy structured array:
        receive_ns, then every field flattened as in hx.Recording
        (header.seq, tension_n[3])."""
        batch = self._native.newest(int(n))
        return _columns_array("receive_ns", batch["receive_ns"], batch["columns"])

    @property
    def dropped(self):
        """Samples that went before they were taken (the queue was full, or the middleware lost them)."""
        return self._native.dropped if self._native is not None else self._dropped_at_close

    @property
    def callback_errors(self):
        """Exceptions a direct callback raised (each printed to stderr; the next sample still came)."""
        return self._native.callback_errors if self._native is not None else 0

    def close(self):
        """Stops the callback thread (if any) and leaves the topic."""
        self._stop.set()
        if self._direct and self._native is not None:
            self._native.stop_listening()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join()
        if self._native is not None:
            self._dropped_at_close = self._native.dropped
        self._native = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Publisher:
    """A writer of one topic with the registry's QoS. Made by Lab.publisher.

    publish(sample) takes a dict of fields (nested dicts for structs,
    sequences or numpy arrays for arrays); fields left out are zero, and
    header.seq (+1 per sample), header.stamp_ns (now) and header.source
    (the lab's name) are filled when not given. Every field is checked
    before anything is written: a NaN, an integer out of its type, a field
    the type does not have, and for the inputs that drive a device (the
    wrench request, the glove and cable commands) a value the reading
    component would clamp or reject, raise ValueError naming the field, and
    nothing reaches the wire."""

    def __init__(self, lab, topic):
        self._native = _hx._Publisher(lab._native, topic)
        self.topic = topic
        self.type = self._native.type

    def publish(self, sample=None, **fields):
        """Publishes one sample; returns its header.seq."""
        sample = dict(sample or {}, **fields)
        try:
            return self._native.publish(sample)
        except RuntimeError as e:
            raise HxError(str(e)) from None

    @property
    def matched(self):
        """Readers matched now."""
        return self._native.matched

    def wait_for_readers(self, count=1, timeout=5.0):
        """Waits until `count` readers matched; False after `timeout` s."""
        end = time.monotonic() + timeout
        while self.matched < count:
            if time.monotonic() > end:
                return False
            time.sleep(0.01)
        return True


_STATE_NAMES = ["starting", "running", "degraded", "stopping", "failed"]


class Lab:
    """A participant of an hx lab, joined as the hx tools join it.

    Lab(domain=None, profiles=None, participant_profile=None, security=None,
        identity=None, name="hx_python", platform_config=None)

    domain: the DDS domain id (default $HX_DOMAIN, else 0). profiles: a Fast
    DDS XML profiles file (default $HX_DDS_PROFILES or config/dds/
    hx_profiles.xml; a lab file's generated profiles to join a lab across
    hosts: hx launch LAB --profiles-out FILE). security / identity: the DDS
    Security directory (hx security init) and the identity in it (hx
    security add), as --security / --identity; they apply to the whole
    process ($HX_SECURITY_DIR, $HX_SECURITY_IDENTITY), the identity
    defaulting to "observer", which may read but not write. A script that
    publishes needs an identity whose role grants its topics (hx security
    add NAME --role demo_environment).

    platform_config: the platform geometry the wrench and cable checks use
    (default config/cable/platform.yaml, the tension solver's default).

        lab = hx.Lab(domain=7)
        lab.topics()                          # {"hx/cable/a/state": {...}, ...}
        effector = lab.subscribe("hx/cable/a/effector")
        wrench = lab.publisher("hx/cable/a/wrench_request")
    """

    def __init__(self, domain=None, profiles=None, participant_profile=None, security=None, identity=None,
                 name="hx_python", platform_config=None):
        if domain is None:
            domain = int(os.environ.get("HX_DOMAIN", "0") or 0)
        if not 0 <= int(domain) <= 232:
            raise ValueError(f"hx: domain {domain} is not in 0..232")
        if security is not None:
            os.environ["HX_SECURITY_DIR"] = os.fspath(security)
        if identity is not None:
            os.environ["HX_SECURITY_IDENTITY"] = identity
        if profiles is None:
            profiles = os.environ.get("HX_DDS_PROFILES", "")
        self.domain = int(domain)
        self.name = name
        try:
            self._native = _hx._Lab(self.domain, os.fspath(profiles), participant_profile or "", name,
                                    os.fspath(platform_config or ""))
        except RuntimeError as e:
            raise HxError(f"hx: cannot join domain {domain}: {e}") from None
        self._subscriptions = []

    @property
    def identity(self):
        """The DDS Security identity this participant uses (when the process is secure)."""
        return self._native.identity

    def topics(self, wait=1.0):
        """The topics other participants of the lab write or read, after
        waiting `wait` s for discovery: {topic: {"type", "writers", "readers"}} (hx topics)."""
        return self._native.topics(float(wait))

    def subscribe(self, topic, callback=None, queue=100, history=1000, timeout=5.0, direct=False):
        """Subscribes to `topic` (a topic of the contract with its device
        named: hx/cable/a/state) with the registry's QoS. queue: samples
        kept until taken (the oldest go first); history: samples kept for
        newest(n). callback(sample), when given, runs in a thread of the
        subscription, or with direct=True in the middleware's listener
        thread (the lowest latency; keep it short: docs/python.md, "Threads
        and the GIL"). A topic outside the contract raises ValueError."""
        s = Subscription(self, topic, queue, history, timeout, callback, direct)
        self._subscriptions.append(s)
        return s

    def publisher(self, topic):
        """A writer of `topic` with the registry's QoS (and, in a secure lab,
        the identity's grants). A topic outside the contract raises ValueError."""
        return Publisher(self, topic)

    def status(self, timeout=2.5):
        """The ComponentStatus of every node heard within `timeout` s, as
        `hx status --json` gives it: [{"component", "host", "pid", "state",
        "target_rate_hz", "rate_hz", "jitter_p50_us", "jitter_p99_us",
        "jitter_max_us", "cycles", "deadline_misses",
        "input_deadline_misses", "last_error", "values": {...}}]."""
        sub = _hx._Subscription(self._native, "hx/diagnostics/status", 1000, 1)
        latest = {}
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            if left <= 0:
                break
            taken = sub.take(min(left, 0.1))
            if taken is None:
                continue
            s = taken[0]
            latest[(s["name"], s["host"], s["pid"])] = s
        out = []
        for key in sorted(latest):
            s = latest[key]
            out.append({
                "component": s["name"], "host": s["host"], "pid": s["pid"],
                "state": _STATE_NAMES[s["state"]] if s["state"] < len(_STATE_NAMES) else "unknown",
                "target_rate_hz": s["target_rate_hz"], "rate_hz": s["loop_rate_hz"],
                "jitter_p50_us": s["jitter_p50_us"], "jitter_p99_us": s["jitter_p99_us"],
                "jitter_max_us": s["jitter_max_us"], "cycles": s["cycles"],
                "deadline_misses": s["deadline_misses"], "input_deadline_misses": s["input_deadline_misses"],
                "last_error": s["last_error"],
                "values": {v["name"]: v["value"] for v in s["values"]},
            })
        return out

    def close(self):
        """Leaves the lab (every subscription first)."""
        for s in self._subscriptions:
            if s._native is not None:
                s.close()
        self._subscriptions = []
        self._native = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def status(domain=None, timeout=2.5, **lab_options):
    """hx status --json from Python: joins the lab, listens `timeout` s,
    returns {"components": [...], "topics": {...}}."""
    with Lab(domain, **lab_options) as lab:
        components = lab.status(timeout)
        return {"components": components, "topics": lab.topics(0)}
