#pragma once
// The command line that reproduces a run, for the reports' Reproduce
// section: `resotherm SUB` and every option the user gave, values quoted
// for a POSIX shell (text::shell_word), a --db URL without its password
// (db::redact_url).
#include <CLI/CLI.hpp>
#include <string>

namespace resotherm::app {

std::string typed_command(const CLI::App& sub);

}  // namespace resotherm::app
