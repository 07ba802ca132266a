// diskgrav.disks: the analytic disks (validation/include/diskgrav/analytic_disk.hpp, docs/analytic-disks.md)
// evaluated on NumPy arrays, so that a Python user measures accuracy against an exact potential.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "diskgrav/analytic_disk.hpp"

namespace diskgrav::python {

namespace {

// One named disk; sigma, phi and the two acceleration components as scalar functions to vectorize.
class Disk {
 public:
  explicit Disk(const std::string& name) : disk_(make_disk(name)) {}
  const AnalyticDisk& disk() const { return *disk_; }
  double sigma(double x, double y) const { return disk_->sigma(x, y); }
  double phi(double x, double y) const { return disk_->phi(x, y); }
  double gx(double x, double y) const { return disk_->accel(x, y).x; }
  double gy(double x, double y) const { return disk_->accel(x, y).y; }
  // (gx, gy) broadcast over x and y, each point's acceleration evaluated once.
  py::tuple accel(const py::array_t<double>& x, const py::array_t<double>& y) const {
    const py::tuple b = py::module_::import("numpy").attr("broadcast_arrays")(x, y);
    const auto bx = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(b[0]);
    const auto by = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(b[1]);
    std::vector<py::ssize_t> shape(bx.shape(), bx.shape() + bx.ndim());
    py::array_t<double> gx(shape), gy(shape);
    for (py::ssize_t k = 0; k < bx.size(); ++k) {
      const Vec2 g = disk_->accel(bx.data()[k], by.data()[k]);
      gx.mutable_data()[k] = g.x;
      gy.mutable_data()[k] = g.y;
    }
    return py::make_tuple(gx, gy);
  }

 private:
  std::unique_ptr<AnalyticDisk> disk_;
};

}  // namespace

void bind_disks(py::module_& parent) {
  py::module_ m = parent.def_submodule("disks", R"doc(
The analytic thin disks with exact in-plane potential and acceleration (G = 1), as the accuracy
harness uses them (docs/analytic-disks.md): ``make(name)`` for a name in ``names()``.)doc");
  py::class_<Disk>(m, "AnalyticDisk", "A thin disk with exact sigma, Phi and g = -grad Phi in the plane.")
      .def("sigma", py::vectorize(&Disk::sigma), py::arg("x"), py::arg("y"),
           "Surface density at (x, y), broadcast over NumPy arrays.")
      .def("phi", py::vectorize(&Disk::phi), py::arg("x"), py::arg("y"),
           "Exact in-plane potential at (x, y); RuntimeError for a density-only disk (paper-disk).")
      .def("accel", &Disk::accel, py::arg("x"), py::arg("y"), "Exact in-plane acceleration (gx, gy) at (x, y).")
      .def_property_readonly("name", [](const Disk& d) { return d.disk().name(); }, "The name make() takes.")
      .def_property_readonly("mass", [](const Disk& d) { return d.disk().mass(); }, "Total mass.")
      .def_property_readonly("extent", [](const Disk& d) { return d.disk().extent(); },
                             "Half-width of the centred square the accuracy harness covers.")
      .def_property_readonly("support_radius", [](const Disk& d) { return d.disk().support_radius(); },
                             "Radius beyond which sigma is zero (inf for infinite disks).")
      .def_property_readonly("mass_outside_extent", [](const Disk& d) { return d.disk().mass_outside_extent(); },
                             "Fraction of the mass outside [-extent, extent]^2.")
      .def_property_readonly("smooth", [](const Disk& d) { return d.disk().smooth(); },
                             "Whether sigma is infinitely differentiable.")
      .def_property_readonly("has_potential", [](const Disk& d) { return d.disk().has_potential(); },
                             "False for density-only profiles.")
      .def_property_readonly("description", [](const Disk& d) { return d.disk().description(); },
                             "One line: profile, parameters, smoothness.")
      .def("__repr__", [](const Disk& d) { return "<diskgrav.disks.AnalyticDisk '" + d.disk().name() + "'>"; });
  m.def("make", [](const std::string& name) { return std::make_unique<Disk>(name); }, py::arg("name"),
        "The named disk with its canonical parameters; ValueError naming the known ones otherwise.");
  m.def("names", &disk_names, "The names make() knows.");
}

}  // namespace diskgrav::python
