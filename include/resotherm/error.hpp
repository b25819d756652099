#pragma once
// resotherm's one error hierarchy (docs/architecture.md, "Error policy").
// Every module but core (which throws nothing) reports what it cannot do
// with one of these; the app maps them to exit statuses in one place
// (apps/resotherm/cli.cpp) and the Python bindings to ValueError in one
// place (python/src/module.cpp).
//
//   Error               what() is one printable line, built with fmt
//   ├─ DataError        bad data: a file, a cell, a record too short for the
//   │                   analysis, a model that cannot be represented; names
//   │                   "file:line:column: ..." where a cell is at fault
//   └─ RequestError     a request that cannot be met as asked: an option or
//                       parameter out of its range, an unknown name
//
// Header-only and without dependencies, so that every module can throw it.
#include <stdexcept>

namespace resotherm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DataError : public Error {
 public:
  using Error::Error;
};

class RequestError : public Error {
 public:
  using Error::Error;
};

}  // namespace resotherm
