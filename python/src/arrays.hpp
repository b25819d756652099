#pragma once
// numpy in and out for the bindings. Inputs arrive as array_t<double,
// c_style | forcecast>: a float64 C-contiguous array is passed through as is
// (pybind11 returns the same object, no copy); float32, other dtypes,
// non-contiguous views and lists are converted once to a new float64 array.
#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace resotherm::python {

namespace py = pybind11;

using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The address of the last input buffer the library read (tests check that a
// float64 contiguous input is read in place).
inline std::uintptr_t& last_input_address() {
  static std::uintptr_t address = 0;
  return address;
}

// A one-dimensional view of `a`; ValueError naming `what` otherwise.
inline std::span<const double> view(const InArray& a, const char* what) {
  if (a.ndim() != 1)
    throw py::value_error(fmt::format("{}: expected a one-dimensional array, got {} dimensions", what, a.ndim()));
  last_input_address() = reinterpret_cast<std::uintptr_t>(a.data());
  return {a.data(), static_cast<std::size_t>(a.shape(0))};
}

template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// Size_t vectors as int64 arrays (numpy's default integer).
inline py::array_t<std::int64_t> to_numpy_i64(const std::vector<std::size_t>& v) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(v.size()));
  auto* p = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) p[i] = static_cast<std::int64_t>(v[i]);
  return out;
}

}  // namespace resotherm::python
