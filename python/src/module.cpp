// sphdrp._core: the Python face of the sphdrp library. Every subcommand runs through the same
// path as the command line: its field table (common/fields.hpp) turns keyword arguments into a
// request, sphdrp::api computes, and the result comes back as the JSON output's members (tables
// as NumPy columns) or as the texts of the files the command writes. python/sphdrp/_api.py makes
// the Python functions (signatures and numpydoc docstrings) from the same tables.
//
// Errors: sphdrp::invalid_input raises ValueError with the parameter spelled as the keyword
// argument ("q: -1 must be finite and > 0"); a value of the wrong type raises TypeError;
// sphdrp::computation_error (an optimiser that failed on valid input) and blow_up raise
// RuntimeError. The computations run without the GIL.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <new>
#include <stdexcept>

#include "modules.hpp"
#include "sphdrp/api/document.hpp"
#include "sphdrp/common/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "sphdrp: dispersion analysis of SPH kernels (the C++ library behind the `sphdrp` command)";
  m.attr("__version__") = sphdrp::api::version();

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // py::type_error and friends: pybind11's own translation (TypeError, ...)
    } catch (const sphdrp::invalid_input& e) {
      PyErr_SetString(PyExc_ValueError, e.render(sphdrp::Spelling::python).c_str());
    } catch (const sphdrp::computation_error& e) {
      PyErr_SetString(PyExc_RuntimeError, sphdrp::message_of(e, sphdrp::Spelling::python).c_str());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, sphdrp::message_of(e, sphdrp::Spelling::python).c_str());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_ValueError, sphdrp::message_of(e, sphdrp::Spelling::python).c_str());
    }
  });

  // NumPy's C API is looked up once, in a function-local static of pybind11 (npy_api::get), whose
  // first use imports numpy. Done lazily, by the first call to make a NumPy array, two threads
  // whose first calls overlap deadlock: one holds that static's guard while the import waits for
  // the GIL, the other holds the GIL while it waits for the guard. Here, at import, it happens
  // once under the GIL (tests/python/test_hostile.py::test_first_calls_from_two_threads).
  (void)py::module_::import("numpy");
  (void)py::array_t<double>(0);

  sphdrp::python::bind_commands(m);
  sphdrp::python::bind_kernel(m);
}
