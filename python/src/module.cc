// _hx: the C++ half of the Python package hx (python/hx). The Python half
// wraps it; see docs/python.md.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace hx::python {
void bind_recording(py::module_& m);
void bind_lab(py::module_& m);
}  // namespace hx::python

PYBIND11_MODULE(_hx, m) {
  m.doc() = "The C++ half of hx (use the package hx)";
  hx::python::bind_recording(m);
  hx::python::bind_lab(m);
}
