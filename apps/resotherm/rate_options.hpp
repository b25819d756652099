#pragma once
// The options adev, hat and stability share: where a rate record comes
// from, which statistic, which τ.
#include <CLI/CLI.hpp>

#include <vector>
#include <string>

#include "choice_option.hpp"
#include "command.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::app {

// --input, --col, --time-col | --rate-hz, --unit on a subcommand.
void add_rate_source_options(CLI::App& sub, workflow::RateSource& source);

// --stat: one of these statistics by its analysis name; the help lists
// them, then the notes.
CLI::Option* add_statistic_option(CLI::App& sub, analysis::Statistic& stat,
                                  const std::vector<analysis::Statistic>& stats, const std::string& notes);

// --taus, checked against analysis::parse_tau_spec's grammar when parsed.
CLI::Option* add_taus_option(CLI::App& sub, std::string& taus, const std::string& help);

}  // namespace resotherm::app
