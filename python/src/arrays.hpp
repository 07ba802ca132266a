// NumPy arrays in and out of the solvers: the checks that refuse a wrong shape or an unusable out=
// array, the read of a density without a copy when it is already C-contiguous float64, and the copy
// of a solver's field into a new array or into the caller's out= (docs/python.md "Arrays").
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <span>
#include <string>

namespace diskgrav::python {

namespace py = pybind11;

// A float64 array read in place when it is C-contiguous float64; any other layout or dtype NumPy can
// cast is converted once, into a temporary, by pybind11's forcecast.
using InputArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A field of rows x cols cells: its shape as the program says it, e.g. "[ny][nx] = [48][64]".
struct FieldShape {
  std::size_t rows = 0, cols = 0;
  std::string slow, fast;  // the index names, e.g. "ny", "nx"
  std::string text() const;
  std::size_t cells() const { return rows * cols; }
};

// `array` as a density of this shape: ValueError naming `what` and both shapes otherwise.
InputArray field_input(const py::handle& array, const FieldShape& shape, const char* what);
// A one-dimensional array of particle coordinates or masses; `length` < 0 accepts any length.
InputArray vector_input(const py::handle& array, py::ssize_t length, const char* what);

// A new float64 array of this shape, or `out` itself after checking it is a writable C-contiguous
// float64 array of this shape (ValueError otherwise).
py::array_t<double> field_output(const py::object& out, const FieldShape& shape, const char* what);
// The same for one-dimensional outputs of `length` values.
py::array_t<double> vector_output(py::ssize_t length);

inline std::span<const double> values(const InputArray& a) {
  return {a.data(), static_cast<std::size_t>(a.size())};
}

}  // namespace diskgrav::python
