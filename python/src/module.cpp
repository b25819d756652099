// _resotherm: the compiled half of the `resotherm` Python package (the
// Pythonic API is in resotherm/__init__.py and resotherm/allantools.py).
// Errors, in one place (the translator below): resotherm's DataError (bad
// data) and RequestError (a request that cannot be met) become ValueError
// with the command's message; an argument of the wrong type is pybind11's
// TypeError.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "column_data.hpp"
#include "resotherm/error.hpp"
#include "resotherm/version.hpp"

PYBIND11_MODULE(_resotherm, m) {
  m.doc() = "resotherm's library (C++): Allan family, calibration, compensation, simulation, report";
  m.attr("__version__") = resotherm::version;
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const resotherm::DataError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const resotherm::RequestError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  resotherm::python::add_analysis(m);
  resotherm::python::add_model(m);
  resotherm::python::add_column_data(m);
  resotherm::python::add_workflow(m);
}
