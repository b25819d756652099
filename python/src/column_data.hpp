#pragma once
// Named columns of doubles from a Python mapping, and back.
//
// In: anything with keys() and __getitem__ whose values are 1-D array-likes
// (a dict of numpy arrays or lists, a pandas DataFrame, a numpy structured
// array's fields via a dict). Each selected column is read with
// numpy.asarray and copied once into a std::vector<double>:
//   - integer and float dtypes are converted to double;
//   - bool arrays are refused (TypeError) unless ColumnOptions::accept_bool
//     (then 0.0 / 1.0): a mask passed by mistake is not data;
//   - object arrays (None, mixed lists) are cast to float; pandas'
//     nullable columns (Int64, Float64) through their to_numpy, pd.NA as
//     NaN; a value that is not a number is a TypeError naming the key;
//   - strings, datetimes, complex numbers: TypeError naming the key
//     (skipped instead, when every column is read and skip_non_numeric);
//   - more than one dimension: ValueError; lengths that differ: ValueError
//     naming both keys; no rows: ValueError unless allow_empty.
// NaN and infinities pass through (what they mean is the caller's rule).
// Every message starts with the argument's name and the key, Python's way:
//   "data['rate_dph'] has 99 values, data['time_s'] has 100".
//
// Out: named columns as a dict of float64 numpy arrays, or a
// pandas.DataFrame when asked for one and pandas imports (else the dict).
//
//   ColumnData d = columns_from_python(obj, {.argument = "data",
//                                            .columns = {"time_s", "freq_hz"}});
//   return columns_to_python(result, d.from_dataframe);
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <vector>

namespace resotherm::python {

struct ColumnData {
  std::vector<std::string> names;            // in the mapping's key order (or ColumnOptions::columns')
  std::vector<std::vector<double>> columns;  // columns[i] is names[i]'s, all of rows() values
  bool from_dataframe = false;               // the input was a pandas.DataFrame

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  void add(std::string name, std::vector<double> values);  // appends (no check)
};

struct ColumnOptions {
  std::string argument = "data";     // the Python argument's name, first in every message
  std::vector<std::string> columns;  // keys to read (KeyError naming a missing one); empty: every key
  bool accept_bool = false;          // bool arrays as 0/1 instead of a TypeError
  bool allow_empty = false;          // columns of no rows (and a mapping of none) accepted
  bool skip_non_numeric = false;     // with columns empty: string/datetime/object columns left out
};

// The columns of `mapping`; TypeError / ValueError / KeyError as above.
ColumnData columns_from_python(pybind11::handle mapping, const ColumnOptions& options = {});

// True when `obj` is a pandas.DataFrame (checked without importing pandas).
bool is_dataframe(pybind11::handle obj);

// Named columns as a dict of numpy arrays, or a DataFrame when
// `as_dataframe` and pandas imports.
pybind11::object columns_to_python(const ColumnData& data, bool as_dataframe);

// Registers _resotherm._column_data(mapping, argument, columns, accept_bool,
// allow_empty, skip_non_numeric, as_dataframe): the round trip, for tests.
void add_column_data(pybind11::module_& m);

}  // namespace resotherm::python
