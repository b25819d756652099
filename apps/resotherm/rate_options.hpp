#pragma once
// The options adev and stability share: where a rate record comes from.
#include <CLI/CLI.hpp>

#include <string>

#include "command.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::app {

// --input, --col, --time-col | --rate-hz, --unit on a subcommand.
void add_rate_source_options(CLI::App& sub, workflow::RateSource& source);

// Runs f(); a request the workflow refuses (no sample interval) becomes a
// usage error that names the options to give.
template <typename F>
auto with_rate_source_advice(F&& f) {
  try {
    return f();
  } catch (const workflow::RequestError& e) {
    throw UsageError(std::string(e.what()) + ": give --time-col C (a time column in s) or --rate-hz R");
  }
}

}  // namespace resotherm::app
