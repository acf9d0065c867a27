// sphdrp.Kernel: the kernel value type of sphdrp::core, evaluated elementwise over NumPy arrays
// (without the GIL), and the built-in kernel list of `sphdrp kernels`.

#include "sphdrp/kernels/kernel.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <functional>

#include "convert.hpp"
#include "modules.hpp"
#include "sphdrp/api/analysis.hpp"

namespace sphdrp::python {

namespace {

/// f elementwise over x (any shape); NaN stays NaN (the kernel's value at a non-number is
/// refused: ValueError naming the argument).
py::array_t<double> vectorise(const char* argument, const py::array_t<double, py::array::forcecast>& x,
                              const std::function<double(double)>& f) {
  py::array_t<double> out(x.request().shape);
  const auto n = x.size();
  const double* in = x.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(in[i])) throw invalid_input(argument, fmt::format("{} must be finite", in[i]));
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) o[i] = f(in[i]);
  }
  return out;
}

}  // namespace

void bind_kernel(py::module_& m) {
  py::class_<Kernel>(m, "Kernel",
                     "An SPH kernel W(r, h) = sigma_d / h^d w(r/h), normalised over its actual support (built-in "
                     "name or kernel file).\n\n"
                     "Parameters\n----------\nname : str\n"
                     "    A built-in kernel (cubic, quintic, wendland_c2, wendland_c4, wendland_c6, gaussian, "
                     "cubic_eq4) or the path of a kernel file written by ``sphdrp.design``.\n\n"
                     "Notes\n-----\n"
                     "``value(r, h, dim)`` and ``derivative(r, h, dim)`` give W and dW/dr (r and h in the same "
                     "length unit, W in 1/length^dim); ``w(q, dim)`` and ``dwdq(q, dim)`` the unnormalised shape "
                     "of q = r/h; ``support_radius(h)`` is kappa h. Each takes a NumPy array (or a number) and "
                     "returns an array of the same shape.\n\n"
                     "Examples\n--------\n"
                     ">>> import sphdrp\n>>> k = sphdrp.Kernel('cubic')\n>>> k.support_radius(1.0)\n2.0\n"
                     ">>> k.value([0.0, 1.0], 1.0, 1)\narray([0.66666667, 0.16666667])\n")
      .def(py::init([](const std::string& name_or_path) { return resolve_kernel(name_or_path); }), py::arg("name"))
      .def_property_readonly("name", &Kernel::name)
      .def_property_readonly("support_factor", &Kernel::support_factor)
      .def_property_readonly("source", &Kernel::source)
      .def_property_readonly("design_q", &Kernel::design_q)
      .def_property_readonly("design_lattice", &Kernel::design_lattice)
      .def_property_readonly("design_integrator", &Kernel::design_integrator,
                             "A fully discrete design's time integrator (leapfrog, rk4); None otherwise.")
      .def_property_readonly("design_cfl", &Kernel::design_cfl,
                             "A fully discrete design's Courant number C = c0 dt/dx; None otherwise.")
      .def("supports_dim", &Kernel::supports_dim, py::arg("dim"))
      .def("sigma", &Kernel::sigma, py::arg("dim"), "sigma_d in W = sigma_d/h^d w(r/h)")
      .def("sigma_text", &Kernel::sigma_text, py::arg("dim"))
      .def("support_radius", &Kernel::support_radius, py::arg("h"))
      .def(
          "w",
          [](const Kernel& k, const py::array_t<double, py::array::forcecast>& q, int dim) {
            if (!k.supports_dim(dim)) (void)k.sigma(dim);  // throws the library's message
            return vectorise("q", q, [&](double x) { return k.w(x, dim); });
          },
          py::arg("q"), py::arg("dim"), "The shape w(q) (unnormalised), elementwise.")
      .def(
          "dwdq",
          [](const Kernel& k, const py::array_t<double, py::array::forcecast>& q, int dim) {
            if (!k.supports_dim(dim)) (void)k.sigma(dim);
            return vectorise("q", q, [&](double x) { return k.dwdq(x, dim); });
          },
          py::arg("q"), py::arg("dim"), "dw/dq (unnormalised), elementwise.")
      .def(
          "value",
          [](const Kernel& k, const py::array_t<double, py::array::forcecast>& r, double h, int dim) {
            return vectorise("r", r, [&](double x) { return k.value(x, h, dim); });
          },
          py::arg("r"), py::arg("h"), py::arg("dim"), "W(r, h) in dimension dim, elementwise.")
      .def(
          "derivative",
          [](const Kernel& k, const py::array_t<double, py::array::forcecast>& r, double h, int dim) {
            return vectorise("r", r, [&](double x) { return k.derivative(x, h, dim); });
          },
          py::arg("r"), py::arg("h"), py::arg("dim"), "dW/dr (r, h) in dimension dim, elementwise.")
      .def("__repr__", [](const Kernel& k) { return fmt::format("<sphdrp.Kernel '{}'>", k.name()); });

  m.def("builtin_kernel_names", &builtin_kernel_names);
  m.def(
      "kernels",
      [] {
        std::vector<api::KernelInfo> list;
        {
          py::gil_scoped_release release;
          list = api::list_kernels();
        }
        return to_python(api::kernels_document(list, "python: sphdrp.kernels()"));
      },
      "`sphdrp kernels list --format json`: the built-in kernels, their support factor, source and normalisation "
      "per dimension.");
}

}  // namespace sphdrp::python
