// Conversions between the generic decoder's Values (hx/cdr_decoder.h) and
// Python objects: structs as dicts, lists of numbers as numpy arrays.
#pragma once

#include <pybind11/pybind11.h>

#include "hx/cdr_columns.h"
#include "hx/cdr_decoder.h"

namespace hx::python {

/// The dict subclass that decoded structs are made of (hx.Sample, set by
/// the package at import: _hx._set_struct_type); nullptr: plain dicts.
PyObject*& struct_type();

/// A decoded sample as nested dicts; a list of numbers (a fixed array) as a
/// numpy array, any other list as a Python list.
pybind11::object to_python(const Value& value);

/// The columns of `table` as (name, numpy array) pairs, fixed columns
/// without a copy per element (the bytes move into the array).
pybind11::list columns_to_python(CdrTable& table);

}  // namespace hx::python
