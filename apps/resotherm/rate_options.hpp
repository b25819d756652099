#pragma once
// The options adev, hat and stability share: where a rate record comes
// from, which statistic, which τ.
#include <CLI/CLI.hpp>

#include <initializer_list>
#include <string>

#include "choice_option.hpp"
#include "command.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::app {

// --input, --col, --time-col | --rate-hz, --unit on a subcommand.
void add_rate_source_options(CLI::App& sub, workflow::RateSource& source);

// The statistics by their analysis names, for add_choice_option.
Choices<analysis::Statistic> statistic_choices(std::initializer_list<analysis::Statistic> stats);

// --taus, checked against analysis::parse_tau_spec's grammar when parsed.
CLI::Option* add_taus_option(CLI::App& sub, std::string& taus, const std::string& help);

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
