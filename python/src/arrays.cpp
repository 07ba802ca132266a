// NumPy arrays in and out of the solvers (arrays.hpp).
#include "arrays.hpp"

namespace diskgrav::python {

std::string FieldShape::text() const {
  return "[" + slow + "][" + fast + "] = [" + std::to_string(rows) + "][" + std::to_string(cols) + "]";
}

namespace {

std::string shape_text(const py::array& a) {
  std::string s;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += "[" + std::to_string(a.shape(d)) + "]";
  return a.ndim() == 0 ? "a scalar" : "shape " + s;
}

InputArray as_input(const py::handle& array, const char* what) {
  if (array.is_none()) throw py::value_error(std::string(what) + " is None, expected an array");
  InputArray a = InputArray::ensure(array);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(what) + ": cannot be read as a float64 array");
  }
  return a;
}

}  // namespace

InputArray field_input(const py::handle& array, const FieldShape& shape, const char* what) {
  InputArray a = as_input(array, what);
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != shape.rows ||
      static_cast<std::size_t>(a.shape(1)) != shape.cols)
    throw py::value_error(std::string(what) + " has " + shape_text(a) + ", the grid needs " + shape.text());
  return a;
}

InputArray vector_input(const py::handle& array, py::ssize_t length, const char* what) {
  InputArray a = as_input(array, what);
  if (a.ndim() != 1) throw py::value_error(std::string(what) + " has " + shape_text(a) + ", expected one dimension");
  if (length >= 0 && a.shape(0) != length)
    throw py::value_error(std::string(what) + " has " + std::to_string(a.shape(0)) + " values, expected " +
                          std::to_string(length) + " (one per particle or point)");
  return a;
}

py::array_t<double> field_output(const py::object& out, const FieldShape& shape, const char* what) {
  const auto rows = static_cast<py::ssize_t>(shape.rows), cols = static_cast<py::ssize_t>(shape.cols);
  if (out.is_none()) return py::array_t<double>({rows, cols});
  if (!py::isinstance<py::array>(out)) throw py::value_error(std::string(what) + " must be a NumPy array");
  const auto a = py::reinterpret_borrow<py::array>(out);
  if (!a.dtype().is(py::dtype::of<double>()))
    throw py::value_error(std::string(what) + " has dtype " + std::string(py::str(a.dtype())) + ", expected float64");
  if (!(a.flags() & py::array::c_style)) throw py::value_error(std::string(what) + " is not C-contiguous");
  if (!a.writeable()) throw py::value_error(std::string(what) + " is read-only");
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(std::string(what) + " has " + shape_text(a) + ", the grid needs " + shape.text());
  return py::reinterpret_borrow<py::array_t<double>>(out);
}

py::array_t<double> vector_output(py::ssize_t length) { return py::array_t<double>(length); }

}  // namespace diskgrav::python
