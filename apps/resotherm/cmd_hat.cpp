// resotherm hat: three-cornered hat of three pairwise difference columns.
#include <fmt/core.h>

#include "command.hpp"
#include "rate_options.hpp"
#include "ulog_option.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/three_cornered_hat.hpp"

namespace resotherm::app {

void add_hat_command(CLI::App& app, Runner& run) {
  struct HatArgs {
    workflow::HatRequest request;
    bool json = false;
  };
  auto args = std::make_shared<HatArgs>();
  auto* sub = app.add_subcommand(
      "hat",
      "Three-cornered hat: the deviation of each of three units a, b, c (e.g. three gyros on one table)\n"
      "from the three pairwise difference columns a-b, b-c, c-a, assuming uncorrelated units (Gray & Allan;\n"
      "NIST SP 1065): sigma_a^2 = (s_ab^2 + s_ca^2 - s_bc^2)/2 per tau. A unit much quieter than the\n"
      "others can get a negative variance estimate: shown as such ('neg', null deviation in JSON).");
  add_rate_source_options(*sub, args->request.source);
  add_topic_option(*sub, args->request.source.topic);
  auto cols = [args](const std::string& text) {
    try {
      args->request.columns = workflow::hat_columns(text);
    } catch (const workflow::RequestError& e) {
      throw CLI::ValidationError(e.what());
    }
  };
  sub->add_option_function<std::string>("--cols", cols, "the three difference columns a-b,b-c,c-a (a name holding a comma in double quotes, as in a CSV header)")->required();
  add_taus_option(*sub, args->request.taus, "as for adev: octave, decade, dense[:N], all, or a list of tau in s");
  using analysis::Statistic;
  add_statistic_option(*sub, args->request.stat,
                       {Statistic::oadev, Statistic::adev, Statistic::mdev, Statistic::hdev, Statistic::ohdev,
                        Statistic::pdev},
                       "the variance of each pair: a deviation, not a time-interval error");
  sub->add_flag("--json", args->json,
                "JSON on stdout (keys tau_s, m, units_deviation {a,b,c}, units_variance, pairs, negative_variances)");
  sub->footer("Example:\n  resotherm hat --input table.csv --cols g1_g2,g2_g3,g3_g1 --rate-hz 100 --unit dph --taus decade");
  on_run(sub, run, [args] {
    auto& a = *args;
    const auto h = workflow::analyse_hat(a.request);
    fmt::print("{}", a.json ? workflow::hat_json(h) : workflow::hat_text(h));
    return exit_ok;
  });
}

}  // namespace resotherm::app
