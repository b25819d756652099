#pragma once
// The command line that reproduces a run, for the reports' Reproduce
// section: `resotherm SUB` and every option the user gave, values quoted
// for a POSIX shell (workflow::shell_word).
#include <CLI/CLI.hpp>
#include <string>

namespace resotherm::app {

std::string typed_command(const CLI::App& sub);

}  // namespace resotherm::app
