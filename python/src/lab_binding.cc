// _hx.Lab, _hx.Subscription, _hx.Publisher: a participant of the lab joined
// as the hx tools join it (hx/core/domain.h: domain, DDS profiles, DDS
// Security from $HX_SECURITY_DIR / $HX_SECURITY_IDENTITY), raw readers and
// writers of any topic of the contract by name (hx/core/topic_registry.h:
// its type and QoS profile), samples decoded and encoded from the IDL
// (hx/cdr_decoder.h, hx/cdr_encoder.h).
//
// Threads: the middleware's listener only signals a Wakeup
// (hx/core/topic_io.h); Subscription.take waits on it with the GIL released
// and takes the sample in the caller's thread, so that no DDS thread runs
// Python (one hand-off from the wire to the script, as a WaitSet in a
// component's own thread; docs/python.md, "Threads and the GIL"). The one
// exception is asked for: a direct callback (Subscription.listen), which the
// Wakeup's hook runs in the listener's thread with the GIL taken there.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <iomanip>
#include <set>
#include <sstream>
#include <thread>

#include "hx/cdr_columns.h"
#include "hx/cdr_encoder.h"
#include "hx/core/clock.h"
#include "hx/core/domain.h"
#include "hx/core/raw.h"
#include "hx/core/security.h"
#include "hx/core/topic_registry.h"
#include "hx/idl_text.h"
#include "endpoints.h"
#include "publish_checks.h"
#include "values.h"

namespace py = pybind11;

namespace hx::python {

namespace {


// The registry entry of `topic`, or a ValueError in the wording of the CLI.
const TopicInfo& contract_topic(const std::string& topic) {
  const TopicInfo* info = find_topic(topic);
  if (!info)
    throw py::value_error("hx: '" + topic + "' is not a topic of the hx contract (hx topics --contract, hx.contract())");
  if (is_topic_pattern(topic))
    throw py::value_error("hx: '" + topic + "' is a pattern: name the device, e.g. " +
                          topic_for(topic, DeviceNames{}));
  return *info;
}

Value from_python(const py::handle& o, const std::string& path);

Value list_from_python(const py::handle& o, const std::string& path) {
  Value v;
  v.kind = Value::Kind::kList;
  std::size_t i = 0;
  for (const py::handle item : o) v.items.push_back(from_python(item, path + "[" + std::to_string(i++) + "]"));
  return v;
}

// numpy's scalar types, looked up once (an import per field cost ~1 µs each).
struct NumpyScalars {
  py::object bool_, integer, floating;
};
const NumpyScalars& numpy_scalars() {
  static const NumpyScalars* types = [] {
    py::module_ np = py::module_::import("numpy");
    return new NumpyScalars{np.attr("bool_"), np.attr("integer"), np.attr("floating")};
  }();
  return *types;
}

// A Python value as the encoder's Value: dicts are structs, sequences lists.
Value from_python(const py::handle& o, const std::string& path) {
  Value v;
  const NumpyScalars& np = numpy_scalars();
  if (PyFloat_Check(o.ptr())) {  // the common case first
    v.kind = Value::Kind::kReal;
    v.real = PyFloat_AS_DOUBLE(o.ptr());
  } else if (py::isinstance<py::bool_>(o) || py::isinstance(o, np.bool_)) {
    v.kind = Value::Kind::kBoolean;
    v.boolean = o.cast<bool>();
  } else if (py::isinstance<py::int_>(o) || py::isinstance(o, np.integer)) {
    const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(o.ptr()));
    if (PyObject_RichCompareBool(i.ptr(), py::int_(0).ptr(), Py_LT) == 1) {
      v.kind = Value::Kind::kInteger;
      v.integer = i.cast<int64_t>();
    } else {
      v.kind = Value::Kind::kUnsigned;
      v.unsigned_integer = i.cast<uint64_t>();
    }
  } else if (py::isinstance(o, np.floating)) {
    v.kind = Value::Kind::kReal;
    v.real = o.cast<double>();
  } else if (py::isinstance<py::str>(o)) {
    v.kind = Value::Kind::kString;
    v.text = o.cast<std::string>();
  } else if (py::isinstance<py::dict>(o)) {
    v.kind = Value::Kind::kStruct;
    for (const auto& [key, item] : o.cast<py::dict>()) {
      const std::string name = py::str(key).cast<std::string>();
      v.fields.emplace_back(name, from_python(item, path.empty() ? name : path + "." + name));
    }
  } else if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o) || py::isinstance<py::array>(o)) {
    v = list_from_python(o, path);
  } else {
    throw py::type_error("hx: " + (path.empty() ? std::string("the sample") : path) + ": a " +
                         py::str(o.get_type().attr("__name__")).cast<std::string>() +
                         " is not a field value (a number, bool, str, dict or list)");
  }
  return v;
}

class Lab {
 public:
  Lab(int domain_id, const std::string& profiles_file, const std::string& participant_profile,
      const std::string& name, const std::string& platform_config)
      : name_(name), limits_{platform_config}, types_(IdlTypes::parse(all_idl())), encoder_(types_) {
    DomainOptions domain;
    domain.domain_id = domain_id;
    domain.profiles_file = profiles_file;
    domain.participant_profile = participant_profile;
    identity_ = security::identity_for(name, true);
    participant_ = std::make_unique<Participant>(participant_options(domain, name, ParticipantRole::kObserver),
                                                 &monitor_);
    std::ostringstream prefix;
    for (auto b : participant_->dds().guid().guidPrefix.value)
      prefix << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(b);
    own_prefix_ = prefix.str();
  }
  ~Lab() { participant_.reset(); }  // its endpoints (Subscriptions, Publishers) keep the Lab alive

  Participant& participant() { return *participant_; }
  const IdlTypes& types() const { return types_; }
  const CdrEncoder& encoder() const { return encoder_; }
  const PublishLimits& limits() const { return limits_; }
  const std::string& name() const { return name_; }
  const std::string& identity() const { return identity_; }

  // {topic: {"type", "writers", "readers"}} of the other participants, after
  // waiting `wait_s` for discovery.
  py::dict topics(double wait_s) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(seen_mutex_);  // two Python threads may ask at once
    {
      const int64_t end = monotonic_ns() + static_cast<int64_t>(wait_s * 1e9);
      do {
        apply(monitor_.drain());
        if (monotonic_ns() >= end) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      } while (true);
    }
    py::gil_scoped_acquire acquire;
    py::dict out;
    for (const auto& [topic, seen] : seen_) {
      if (seen.writers.empty() && seen.readers.empty()) continue;
      py::dict t;
      t["type"] = seen.type;
      t["writers"] = seen.writers.size();
      t["readers"] = seen.readers.size();
      out[py::str(topic)] = t;
    }
    return out;
  }

 private:
  struct Seen {
    std::string type;
    std::set<std::string> writers, readers;
  };
  void apply(const std::vector<EndpointInfo>& events) {
    for (const EndpointInfo& e : events) {
      if (e.participant_guid_prefix == own_prefix_) continue;
      Seen& s = seen_[e.topic];
      s.type = e.type;
      auto& set = e.is_writer ? s.writers : s.readers;
      if (e.alive) set.insert(e.guid);
      else set.erase(e.guid);
    }
  }

  std::string name_, identity_, own_prefix_;
  PublishLimits limits_;
  IdlTypes types_;
  CdrEncoder encoder_;
  DiscoveryMonitor monitor_;
  std::unique_ptr<Participant> participant_;
  std::map<std::string, Seen> seen_;
  std::mutex seen_mutex_;
};

class Subscription {
 public:
  Subscription(std::shared_ptr<Lab> lab, const std::string& topic, int queue, int history)
      : lab_(std::move(lab)), topic_(topic), info_(contract_topic(topic)), type_(schema_name(info_.type_name)),
        queue_(static_cast<std::size_t>(std::max(queue, 1))), history_(static_cast<std::size_t>(std::max(history, 1))) {
    if (const std::string why = security::refusal(lab_->identity(), {topic}, false); !why.empty())
      throw py::value_error("hx: " + why);
    reader_ = make_reader(lab_->participant(), topic, std::string(info_.type_name),
                          lab_->participant().reader_qos(std::string(info_.qos_profile)),
                          static_cast<int>(std::max(queue_, history_)), &wakeup_);
  }
  ~Subscription() {
    {
      // A direct callback may be waiting for the GIL in the middleware's
      // thread, and deleting the reader waits for that thread: let it finish.
      py::gil_scoped_release release;
      wakeup_.set_hook({});
      reader_.reset();  // before the Lab's participant
    }
    callback_ = py::object();
  }

  /// Direct mode: `callback((dict, receive_ns))` for each sample, in the
  /// middleware's listener thread with the GIL taken there (one hand-off
  /// less than a thread of the script's). An exception in it is printed and
  /// counted, and the next sample still comes.
  void listen(py::function callback) {
    callback_ = std::move(callback);
    wakeup_.set_hook([this] { dispatch(); });
  }
  void stop_listening() {
    py::gil_scoped_release release;
    wakeup_.set_hook({});
  }
  uint64_t callback_errors() const { return callback_errors_.load(); }

  const std::string& topic() const { return topic_; }
  const std::string& type() const { return type_; }
  uint64_t dropped() const { return dropped_ + reader_->lost(); }

  // The oldest unread sample as (dict, receive_ns), or None after timeout_s.
  py::object take(double timeout_s) {
    Entry e;
    bool got = false;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      const auto end = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(std::max(timeout_s, 0.0)));
      while (true) {
        drain();
        if (!pending_.empty()) {
          e = std::move(pending_.front());
          pending_.pop_front();
          got = true;
          break;
        }
        const auto now = std::chrono::steady_clock::now();
        if (now >= end) break;
        const std::chrono::steady_clock::duration left = end - now;
        wakeup_.wait_for(std::min<std::chrono::steady_clock::duration>(left, std::chrono::milliseconds(50)));
      }
    }
    if (!got) return py::none();
    return decoded(e);
  }

  // Every unread sample, oldest first, without waiting.
  py::list take_all() {
    std::deque<Entry> taken;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drain();
      taken.swap(pending_);
    }
    py::list out;
    for (const Entry& e : taken) out.append(decoded(e));
    return out;
  }

  // The newest `n` samples received (read or not) as columns, for a
  // structured array: {"receive_ns": array, "columns": [(name, array)]}.
  py::dict newest(std::size_t n) {
    std::vector<int64_t> receive;
    std::unique_ptr<CdrTable> table;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drain();
      table = std::make_unique<CdrTable>(lab_->types(), type_);
      const std::size_t count = std::min(n, history_buffer_.size());
      table->reserve(count);
      for (std::size_t i = history_buffer_.size() - count; i < history_buffer_.size(); ++i) {
        try {
          table->append(history_buffer_[i].sample.bytes.data(), history_buffer_[i].sample.bytes.size());
          receive.push_back(history_buffer_[i].receive_ns);
        } catch (const IdlError&) {
        }
      }
    }
    py::dict out;
    out["receive_ns"] = py::array_t<int64_t>(static_cast<py::ssize_t>(receive.size()), receive.data());
    out["columns"] = columns_to_python(*table);
    return out;
  }

 private:
  struct Entry {
    RawSample sample;
    int64_t receive_ns = 0;
  };
  static std::string schema_name(std::string_view type) {
    std::string t(type);
    return t.rfind("::", 0) == 0 ? t.substr(2) : t;
  }

  // Moves what the reader holds into the queue and the history (mutex_ held).
  void drain() {
    int64_t receive_ns = 0;
    while (reader_->take(scratch_, receive_ns)) {
      if (receive_ns <= 0) receive_ns = realtime_ns();
      history_buffer_.push_back({scratch_, receive_ns});
      if (history_buffer_.size() > history_) history_buffer_.pop_front();
      pending_.push_back({std::move(scratch_), receive_ns});
      if (pending_.size() > queue_) {
        pending_.pop_front();
        ++dropped_;
      }
      scratch_ = RawSample{};
    }
  }

  /// The middleware's thread (the Wakeup's hook): every waiting sample to the callback.
  void dispatch() {
    if (!Py_IsInitialized() || _Py_IsFinalizing()) return;
    py::gil_scoped_acquire acquire;
    // Keep this thread's Python thread state for the next sample: made and
    // freed with each acquire, it cost ~10 us a sample (bench/platform_env.sh pydirect).
    thread_local bool kept = false;
    if (!kept) {
      acquire.inc_ref();
      kept = true;
    }
    std::deque<Entry> taken;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drain();
      taken.swap(pending_);
    }
    for (const Entry& e : taken) {
      try {
        callback_(decoded(e));
      } catch (py::error_already_set& error) {
        ++callback_errors_;
        error.discard_as_unraisable(py::str("hx: " + topic_ + " callback"));
      } catch (const std::exception& error) {
        ++callback_errors_;
        py::print("hx:", topic_, "callback:", error.what(), py::arg("file") = py::module_::import("sys").attr("stderr"));
      }
    }
  }

  py::object decoded(const Entry& e) const {
    Value v;
    try {
      v = lab_->types().decode(type_, e.sample.bytes);
    } catch (const IdlError& error) {
      throw py::value_error("hx: " + topic_ + ": cannot decode a " + std::to_string(e.sample.bytes.size()) +
                            "-byte sample: " + error.what());
    }
    return py::make_tuple(to_python(v), e.receive_ns);
  }

  std::shared_ptr<Lab> lab_;
  std::string topic_;
  const TopicInfo& info_;
  std::string type_;
  std::size_t queue_, history_;
  Wakeup wakeup_;
  std::unique_ptr<SampleReader> reader_;
  std::mutex mutex_;
  std::deque<Entry> pending_, history_buffer_;
  RawSample scratch_;
  uint64_t dropped_ = 0;
  py::object callback_;
  std::atomic<uint64_t> callback_errors_{0};
};

class Publisher {
 public:
  Publisher(std::shared_ptr<Lab> lab, const std::string& topic)
      : lab_(std::move(lab)), topic_(topic), info_(contract_topic(topic)) {
    type_ = std::string(info_.type_name);
    if (type_.rfind("::", 0) == 0) type_ = type_.substr(2);
    if (const std::string why = security::refusal(lab_->identity(), {topic}, true); !why.empty())
      throw py::value_error("hx: " + why);
    // Every hx type that starts with a SampleHeader has it as "header" (hx/common.idl).
    CdrTable layout(lab_->types(), type_);
    has_header_ = !layout.columns().empty() && layout.columns()[0].name == "header.seq";
    writer_ = make_writer(lab_->participant(), topic, std::string(info_.type_name),
                          lab_->participant().writer_qos(std::string(info_.qos_profile)));
  }
  ~Publisher() { writer_.reset(); }

  const std::string& topic() const { return topic_; }
  const std::string& type() const { return type_; }
  int matched() const { return writer_->matched(); }
  uint64_t seq() const { return seq_; }

  // Encodes and checks `sample` (a dict of fields); header.seq, stamp_ns and
  // source are filled when not given. Raises ValueError naming the field;
  // nothing is written then.
  uint64_t publish(const py::dict& sample) {
    Value v = from_python(sample, "");
    fill_header(v);
    std::vector<uint8_t> bytes;
    try {
      bytes = lab_->encoder().encode(type_, v);
    } catch (const IdlError& e) {
      throw py::value_error("hx: " + topic_ + ": " + e.what() + " (nothing published)");
    }
    if (const std::string why = publish_refusal(type_, bytes, lab_->limits()); !why.empty())
      throw py::value_error("hx: " + topic_ + ": " + why + " (nothing published)");
    bool written;
    {
      py::gil_scoped_release release;
      written = writer_->write(bytes);
    }
    if (!written) throw std::runtime_error("hx: " + topic_ + ": the DDS write failed");
    return last_seq_;
  }

 private:
  void fill_header(Value& v) {
    if (v.kind != Value::Kind::kStruct) return;
    if (!has_header_) return;
    const Value* existing = v.find("header");
    Value header;
    header.kind = Value::Kind::kStruct;
    if (existing) header = *existing;
    auto set_if_missing = [&](const std::string& name, Value value) {
      if (!header.find(name)) header.fields.emplace_back(name, std::move(value));
    };
    Value seq;
    seq.kind = Value::Kind::kUnsigned;
    seq.unsigned_integer = ++seq_;
    set_if_missing("seq", seq);
    Value stamp;
    stamp.kind = Value::Kind::kInteger;
    stamp.integer = realtime_ns();
    set_if_missing("stamp_ns", stamp);
    Value source;
    source.kind = Value::Kind::kString;
    source.text = lab_->name();
    set_if_missing("source", source);
    const Value* s = header.find("seq");
    last_seq_ = s && s->kind == Value::Kind::kUnsigned ? s->unsigned_integer : seq_;
    if (existing) {
      for (auto& [name, field] : v.fields)
        if (name == "header") field = header;
    } else {
      v.fields.insert(v.fields.begin(), {"header", header});
    }
  }

  std::shared_ptr<Lab> lab_;
  std::string topic_;
  const TopicInfo& info_;
  std::string type_;
  std::unique_ptr<SampleWriter> writer_;
  uint64_t seq_ = 0, last_seq_ = 0;
  bool has_header_ = false;
};

}  // namespace

void bind_lab(py::module_& m) {
  py::class_<Lab, std::shared_ptr<Lab>>(m, "_Lab")
      .def(py::init<int, const std::string&, const std::string&, const std::string&, const std::string&>(),
           py::arg("domain"), py::arg("profiles"), py::arg("participant_profile"), py::arg("name"),
           py::arg("platform_config"))
      .def_property_readonly("identity", &Lab::identity)
      .def("topics", &Lab::topics, py::arg("wait_s"));
  py::class_<Subscription>(m, "_Subscription")
      .def(py::init<std::shared_ptr<Lab>, const std::string&, int, int>())
      .def_property_readonly("topic", &Subscription::topic)
      .def_property_readonly("type", &Subscription::type)
      .def_property_readonly("dropped", &Subscription::dropped)
      .def("take", &Subscription::take, py::arg("timeout_s"))
      .def("take_all", &Subscription::take_all)
      .def("newest", &Subscription::newest, py::arg("n"))
      .def("listen", &Subscription::listen, py::arg("callback"))
      .def("stop_listening", &Subscription::stop_listening)
      .def_property_readonly("callback_errors", &Subscription::callback_errors);
  py::class_<Publisher>(m, "_Publisher")
      .def(py::init<std::shared_ptr<Lab>, const std::string&>())
      .def_property_readonly("topic", &Publisher::topic)
      .def_property_readonly("type", &Publisher::type)
      .def_property_readonly("matched", &Publisher::matched)
      .def("publish", &Publisher::publish, py::arg("sample"));
  m.def("_typed_types", &typed_type_names, "The DDS types that have typed endpoints (data sharing)");
  m.def("contract", [] {
    py::list out;
    for (const TopicInfo& t : topic_registry()) {
      py::dict d;
      d["name"] = std::string(t.name);
      d["type"] = std::string(t.type_name);
      d["qos"] = std::string(t.qos_profile);
      d["writers"] = std::string(t.writers);
      d["summary"] = std::string(t.summary);
      out.append(d);
    }
    return out;
  });
}

}  // namespace hx::python
