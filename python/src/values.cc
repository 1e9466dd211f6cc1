#include "values.h"

#include <pybind11/numpy.h>

namespace py = pybind11;

namespace hx::python {

namespace {

bool is_number(const Value& v) {
  return v.kind == Value::Kind::kInteger || v.kind == Value::Kind::kUnsigned || v.kind == Value::Kind::kReal;
}

// A numpy array that owns `bytes` (moved in): no copy of the data.
py::array owning_array(const char* code, std::size_t rows, std::size_t width, std::vector<uint8_t>&& bytes) {
  auto* owned = new std::vector<uint8_t>(std::move(bytes));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<uint8_t>*>(p); });
  return py::array(py::dtype(code), {rows}, {width}, owned->data(), free_when_done);
}

}  // namespace

PyObject*& struct_type() {
  static PyObject* type = nullptr;  // a strong reference, kept for the process
  return type;
}

py::object to_python(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kInteger: return py::int_(v.integer);
    case Value::Kind::kUnsigned: return py::int_(v.unsigned_integer);
    case Value::Kind::kReal: return py::float_(v.real);
    case Value::Kind::kBoolean: return py::bool_(v.boolean);
    case Value::Kind::kString: return py::str(v.text);
    case Value::Kind::kList: {
      bool numbers = !v.items.empty();
      bool reals = false;
      for (const Value& item : v.items) {
        numbers = numbers && is_number(item);
        reals = reals || item.kind == Value::Kind::kReal;
      }
      if (numbers && reals) {
        py::array_t<double> out(static_cast<py::ssize_t>(v.items.size()));
        auto view = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < v.items.size(); ++i) view(static_cast<py::ssize_t>(i)) = v.items[i].as_number();
        return std::move(out);
      }
      if (numbers) {
        py::array_t<int64_t> out(static_cast<py::ssize_t>(v.items.size()));
        auto view = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < v.items.size(); ++i) {
          const Value& item = v.items[i];
          view(static_cast<py::ssize_t>(i)) =
              item.kind == Value::Kind::kUnsigned ? static_cast<int64_t>(item.unsigned_integer) : item.integer;
        }
        return std::move(out);
      }
      py::list out;
      for (const Value& item : v.items) out.append(to_python(item));
      return std::move(out);
    }
    case Value::Kind::kStruct: {
      // hx.Sample (a dict with attribute access) when the package set it.
      py::object out = struct_type() ? py::reinterpret_steal<py::object>(PyObject_CallNoArgs(struct_type()))
                                     : py::dict();
      if (!out) throw py::error_already_set();
      for (const auto& [name, field] : v.fields) {
        if (PyDict_SetItem(out.ptr(), py::str(name).ptr(), to_python(field).ptr()) != 0) throw py::error_already_set();
      }
      return out;
    }
  }
  return py::none();
}

py::list columns_to_python(CdrTable& table) {
  py::list out;
  const std::size_t rows = table.rows();
  for (CdrColumn& c : table.columns()) {
    py::object array;
    if (c.type == CdrColumn::Type::kText) {
      py::array column(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows)});
      auto* items = static_cast<PyObject**>(column.mutable_data());
      // Texts repeat (header.source is one name per writer): a repeated
      // text shares the previous row's str.
      for (std::size_t i = 0; i < rows; ++i) {
        Py_XDECREF(items[i]);
        if (i > 0 && c.texts[i] == c.texts[i - 1]) {
          Py_INCREF(items[i - 1]);
          items[i] = items[i - 1];
        } else {
          items[i] = py::str(c.texts[i]).release().ptr();
        }
      }
      array = column;
    } else if (c.type == CdrColumn::Type::kValue) {
      py::array column(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows)});
      auto* items = static_cast<PyObject**>(column.mutable_data());
      for (std::size_t i = 0; i < rows; ++i) {
        Py_XDECREF(items[i]);
        items[i] = to_python(c.values[i]).release().ptr();
      }
      array = column;
    } else {
      array = owning_array(numpy_code(c.type), rows, c.width, std::move(c.fixed));
    }
    out.append(py::make_tuple(c.name, array));
  }
  return out;
}

}  // namespace hx::python
