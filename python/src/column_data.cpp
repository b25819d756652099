// Python mappings ↔ named columns of doubles (column_data.hpp).
#include "column_data.hpp"

#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <utility>

namespace resotherm::python {

namespace py = pybind11;

void ColumnData::add(std::string name, std::vector<double> values) {
  names.push_back(std::move(name));
  columns.push_back(std::move(values));
}

bool is_dataframe(py::handle obj) {
  const py::handle type = reinterpret_cast<PyObject*>(Py_TYPE(obj.ptr()));
  const std::string module = py::str(type.attr("__module__"));
  return module.rfind("pandas", 0) == 0 && std::string(py::str(type.attr("__name__"))) == "DataFrame";
}

namespace {

std::string label(const ColumnOptions& o, const std::string& key) { return fmt::format("{}['{}']", o.argument, key); }

// Kinds numpy gives a column: b bool, i/u integers, f floats, O objects;
// the rest (U/S strings, M/m datetimes, c complex, V records) are no number.
enum class Kind { number, boolean, object, other };

Kind kind_of(const py::array& a) {
  switch (a.dtype().kind()) {
    case 'i':
    case 'u':
    case 'f': return Kind::number;
    case 'b': return Kind::boolean;
    case 'O': return Kind::object;
    default: return Kind::other;
  }
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()); }

// One column as doubles; `skipped` set (and nothing read) for a column left out.
std::vector<double> read_column(py::handle value, const std::string& key, const ColumnOptions& o, bool& skipped) {
  const py::object asarray = py::module_::import("numpy").attr("asarray");
  skipped = false;
  py::array a;
  try {
    a = asarray(value);
  } catch (const py::error_already_set& e) {
    throw py::type_error(fmt::format("{} is not an array of numbers ({})", label(o, key), e.what()));
  }
  if (a.ndim() != 1)
    throw py::value_error(fmt::format("{} must be one-dimensional, not {}-dimensional", label(o, key), a.ndim()));
  // pandas' nullable columns (Int64, Float64, boolean) give objects with
  // pd.NA, which float() refuses: their own conversion, NA as NaN.
  if (kind_of(a) == Kind::object && py::hasattr(value, "to_numpy")) {
    try {
      a = value.attr("to_numpy")(py::arg("dtype") = "float64",
                                 py::arg("na_value") = std::numeric_limits<double>::quiet_NaN());
    } catch (const py::error_already_set&) {
      PyErr_Clear();  // (not numbers: judged below as any object column)
    }
  }
  const Kind k = kind_of(a);
  const bool may_skip = o.skip_non_numeric && o.columns.empty();
  if (k == Kind::other) {
    if (may_skip) {
      skipped = true;
      return {};
    }
    throw py::type_error(fmt::format("{} must hold numbers, not {}", label(o, key), dtype_text(a)));
  }
  if (k == Kind::boolean && !o.accept_bool)
    throw py::type_error(fmt::format("{} is a bool array; give numbers (e.g. .astype(float))", label(o, key)));
  py::array_t<double, py::array::c_style> d;
  try {
    d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!d) throw py::error_already_set();
  } catch (const py::error_already_set&) {
    PyErr_Clear();
    if (may_skip) {  // (objects that are not numbers: text, say)
      skipped = true;
      return {};
    }
    throw py::type_error(fmt::format("{} holds a value that is not a number (dtype {})", label(o, key), dtype_text(a)));
  }
  return {d.data(), d.data() + d.size()};
}

std::vector<std::string> keys_of(py::handle mapping, const ColumnOptions& o) {
  if (!o.columns.empty()) return o.columns;
  if (!py::hasattr(mapping, "keys") || !py::hasattr(mapping, "__getitem__"))
    throw py::type_error(
        fmt::format("{} must be a mapping of column name to array (a dict or a pandas DataFrame), not {}", o.argument,
                    std::string(py::str(py::type::handle_of(mapping).attr("__name__")))));
  std::vector<std::string> out;
  for (py::handle k : mapping.attr("keys")()) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("{}: column names must be strings, not {} ({})", o.argument,
                                       std::string(py::str(py::type::handle_of(k).attr("__name__"))),
                                       std::string(py::repr(k))));
    out.push_back(k.cast<std::string>());
  }
  return out;
}

}  // namespace

ColumnData columns_from_python(py::handle mapping, const ColumnOptions& o) {
  ColumnData out;
  out.from_dataframe = is_dataframe(mapping);
  const std::vector<std::string> keys = keys_of(mapping, o);
  if (!o.columns.empty() && !py::hasattr(mapping, "__getitem__"))
    throw py::type_error(
        fmt::format("{} must be a mapping of column name to array (a dict or a pandas DataFrame)", o.argument));
  for (const std::string& key : keys) {
    py::object value;
    try {
      value = mapping.attr("__getitem__")(py::str(key));
    } catch (const py::error_already_set& e) {
      if (!e.matches(PyExc_KeyError)) throw;
      throw py::key_error(fmt::format("{} has no column '{}'", o.argument, key));
    }
    bool skipped = false;
    std::vector<double> v = read_column(value, key, o, skipped);
    if (skipped) continue;
    if (!out.columns.empty() && v.size() != out.rows())
      throw py::value_error(
          fmt::format("{} has {} values, {} has {}", label(o, key), v.size(), label(o, out.names.front()), out.rows()));
    out.add(key, std::move(v));
  }
  if (!o.allow_empty && out.columns.empty()) throw py::value_error(fmt::format("{} has no columns", o.argument));
  if (!o.allow_empty && out.rows() == 0) throw py::value_error(fmt::format("{} is empty", label(o, out.names.front())));
  return out;
}

py::object columns_to_python(const ColumnData& data, bool as_dataframe) {
  py::dict d;
  for (std::size_t i = 0; i < data.names.size(); ++i) {
    const auto& c = data.columns[i];
    py::array_t<double> a(static_cast<py::ssize_t>(c.size()));
    std::copy(c.begin(), c.end(), a.mutable_data());
    d[py::str(data.names[i])] = a;
  }
  if (!as_dataframe) return d;
  py::object pandas;
  try {
    pandas = py::module_::import("pandas");
  } catch (const py::error_already_set&) {
    return d;  // no pandas: the dict
  }
  return pandas.attr("DataFrame")(d, py::arg("copy") = false);
}

void add_column_data(py::module_& m) {
  m.def(
      "_column_data",
      [](py::handle mapping, const std::string& argument, const std::vector<std::string>& columns, bool accept_bool,
         bool allow_empty, bool skip_non_numeric, py::object as_dataframe) {
        const ColumnData d = columns_from_python(
            mapping, {.argument = argument, .columns = columns, .accept_bool = accept_bool,
                      .allow_empty = allow_empty, .skip_non_numeric = skip_non_numeric});
        const bool df = as_dataframe.is_none() ? d.from_dataframe : as_dataframe.cast<bool>();
        return columns_to_python(d, df);
      },
      py::arg("mapping"), py::arg("argument") = "data", py::arg("columns") = std::vector<std::string>{},
      py::arg("accept_bool") = false, py::arg("allow_empty") = false, py::arg("skip_non_numeric") = false,
      py::arg("as_dataframe") = py::none(),
      "The column converter's round trip (column_data.hpp): a mapping → named float64 columns → a dict, or a "
      "DataFrame where one went in.");
}

}  // namespace resotherm::python
