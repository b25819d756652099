#pragma once
// `resotherm hat` in one call: three pairwise difference columns (a − b,
// b − c, c − a) of one CSV file or ULog topic → each unit's deviation per τ
// (analysis/three_cornered_hat.hpp), as JSON and as text.
#include <array>
#include <string>
#include <string_view>

#include "resotherm/analysis/three_cornered_hat.hpp"
#include "resotherm/workflow/rate_record.hpp"

namespace resotherm::workflow {

struct HatRequest {
  RateSource source;                      // input, time column or rate, unit, delimiter (its column unused)
  std::array<std::string, 3> columns;     // ab, bc, ca
  std::string taus = "octave";            // analysis::parse_tau_spec's grammar
  analysis::Statistic stat = analysis::Statistic::oadev;
};

struct HatAnalysis {
  HatRequest request;
  RateRecord record;  // of the first column, without its samples
  std::size_t n_samples = 0;
  analysis::ThreeCorneredHat hat;
};

// `--cols ab,bc,ca` split by column_names(); RequestError for what that
// refuses or other than three names.
std::array<std::string, 3> hat_columns(std::string_view text);

// RequestError for a bad τ list or statistic or a column named twice,
// io::DataError for bad data (a constant column). The three columns are
// read in one pass (read_rate_input: stdin and pipes work, a ULog topic).
HatAnalysis analyse_hat(const HatRequest& request);
std::string hat_json(const HatAnalysis& h);
std::string hat_text(const HatAnalysis& h);

}  // namespace resotherm::workflow
