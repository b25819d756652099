#pragma once
// The workflow layer's one error idiom: bad data (a file, a cell, a model)
// is an io::DataError; a request the workflow cannot carry out as asked (an
// unknown scenario, a sample interval that nothing gives) is a RequestError.
// The app maps DataError to exit status 1 and RequestError to 2 (docs/cli-contract.md).
// A RequestError may name the option of the command that sets the field
// ("--jobs: expected 1 to 256"): the command line is the workflow's main user.
#include <stdexcept>

namespace resotherm::workflow {

struct RequestError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A rate record with neither a time column nor a sample rate: the app adds
// which options give one.
struct UnknownSampleInterval : RequestError {
  using RequestError::RequestError;
};

}  // namespace resotherm::workflow
