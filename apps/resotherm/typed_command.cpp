#include "typed_command.hpp"

#include "resotherm/db/database_url.hpp"
#include "resotherm/text/escape.hpp"

namespace resotherm::app {

std::string typed_command(const CLI::App& sub) {
  std::string cmd = "resotherm " + sub.get_name();
  for (const auto* opt : sub.get_options()) {
    if (opt->count() == 0 || opt->get_name() == "--help") continue;
    if (opt->get_type_size() == 0) {  // a flag: its name as often as given
      for (std::size_t i = 0; i < opt->count(); ++i) cmd += " " + opt->get_name();
      continue;
    }
    // A database URL as it may be shown: no password in a report.
    const bool url = opt->get_name() == "--db";
    for (const auto& v : opt->results())
      cmd += " " + opt->get_name() + " " + text::shell_word(url ? db::redact_url(v) : v);
  }
  return cmd;
}

}  // namespace resotherm::app
