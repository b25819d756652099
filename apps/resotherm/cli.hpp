#pragma once
// The whole `resotherm` command line, apart from main(): the fuzz target
// fuzz/cli_options_fuzz.cpp builds the same app and runs it in-process.
#include <string_view>

#include "command.hpp"

namespace resotherm::app {

// Declares the subcommands on app: only the one named `only` if it names
// one (`resotherm adev ...`: building CLI11's options of all twelve was
// ~1.2 ms of every start), else all of them (the top-level help, a typo).
void add_all_commands(CLI::App& app, Runner& run, std::string_view only = {});

// main()'s body: parse, run the chosen command, flush stdout, and map what
// escapes to the exit status (docs/cli-contract.md): 0 ok, 1 bad data, 2 bad usage.
int run_cli(int argc, const char* const* argv);

}  // namespace resotherm::app
