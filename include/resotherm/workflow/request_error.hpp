#pragma once
// The workflow layer's names for resotherm's errors (resotherm/error.hpp):
// bad data (a file, a cell, a model) is an io::DataError; a request the
// workflow cannot carry out as asked (an unknown scenario, a sample interval
// that nothing gives) is a RequestError. The app maps DataError to exit
// status 1 and RequestError to 2. A RequestError may name the option of the
// command that sets the field ("--jobs: expected 1 to 256"): the command
// line is the workflow's main user.
#include "resotherm/error.hpp"

namespace resotherm::workflow {

using RequestError = resotherm::RequestError;

// A rate record with neither a time column nor a sample rate: the app adds
// which options give one.
struct UnknownSampleInterval : RequestError {
  using RequestError::RequestError;
};

}  // namespace resotherm::workflow
