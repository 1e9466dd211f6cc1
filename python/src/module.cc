// _hx: the C++ half of the Python package hx (python/hx). The Python half
// wraps it; see docs/python.md.
#include <pybind11/pybind11.h>

#include "values.h"

namespace py = pybind11;

namespace hx::python {
void bind_recording(py::module_& m);
void bind_lab(py::module_& m);
}  // namespace hx::python

PYBIND11_MODULE(_hx, m) {
  m.doc() = "The C++ half of hx (use the package hx)";
  hx::python::bind_recording(m);
  hx::python::bind_lab(m);
  m.def("_set_struct_type", [](py::object type) {
    Py_XDECREF(hx::python::struct_type());
    hx::python::struct_type() = type.release().ptr();
  }, "The dict subclass decoded structs are made of (hx.Sample)");
}
