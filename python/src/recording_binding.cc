// _hx.Recording: an MCAP recording read by the recorder's McapReader and
// decoded into columns by the CdrTable of hx_idl_text. hx/recording.py makes
// numpy structured arrays and DataFrames of them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/topic_tables.h"
#include "values.h"

namespace py = pybind11;

namespace hx::python {

namespace {

class Recording {
 public:
  Recording(const std::string& path, bool force_scan)
      : path_(path), reader_(recorder::McapReader::openFile(path, {force_scan, true})) {
    summary_ = reader_.summary();
  }

  bool indexed() const { return summary_.indexed; }
  bool ok() { return reader_.ok(); }
  std::vector<std::string> diagnostics() {
    std::vector<std::string> out;
    for (const auto& d : reader_.diagnostics()) out.push_back(d.toString());
    return out;
  }

  py::dict summary() const {
    py::dict out;
    out["path"] = path_;
    out["profile"] = summary_.profile;
    out["library"] = summary_.library;
    out["indexed"] = summary_.indexed;
    out["messages"] = summary_.message_count;
    out["start_ns"] = summary_.message_start_time_ns;
    out["end_ns"] = summary_.message_end_time_ns;
    py::list channels;
    for (const auto& c : summary_.channels) {
      py::dict ch;
      ch["topic"] = c.topic;
      ch["type"] = c.schema_name;
      ch["encoding"] = c.message_encoding;
      ch["messages"] = c.message_count;
      ch["first_ns"] = c.first_log_time_ns;
      ch["last_ns"] = c.last_log_time_ns;
      channels.append(ch);
    }
    out["channels"] = channels;
    return out;
  }

  // topic -> {"type", "log_time_ns", "columns": [(name, array)], "undecoded", "error"}
  py::dict read(const std::vector<std::string>& topics) {
    std::vector<recorder::TopicTable> tables;
    {
      py::gil_scoped_release release;  // the decode is C++ only
      tables = recorder::read_topic_tables(reader_, topics);
    }
    py::dict out;
    for (recorder::TopicTable& t : tables) {
      py::dict entry;
      entry["type"] = t.type;
      auto* times = new std::vector<uint64_t>(std::move(t.log_time_ns));
      py::capsule free_times(times, [](void* p) { delete static_cast<std::vector<uint64_t>*>(p); });
      entry["log_time_ns"] = py::array_t<uint64_t>({times->size()}, {sizeof(uint64_t)}, times->data(), free_times);
      entry["columns"] = t.table ? columns_to_python(*t.table) : py::list();
      entry["undecoded"] = t.undecoded;
      entry["error"] = t.first_error;
      out[py::str(t.topic)] = entry;
    }
    return out;
  }

 private:
  std::string path_;
  recorder::McapReader reader_;
  recorder::McapSummary summary_;
};

}  // namespace

void bind_recording(py::module_& m) {
  py::class_<Recording>(m, "_Recording")
      .def(py::init<const std::string&, bool>(), py::arg("path"), py::arg("force_scan") = false)
      .def_property_readonly("indexed", &Recording::indexed)
      .def("ok", &Recording::ok)
      .def("diagnostics", &Recording::diagnostics)
      .def("summary", &Recording::summary)
      .def("read", &Recording::read, py::arg("topics") = std::vector<std::string>{});
}

}  // namespace hx::python
