#pragma once
// How a subcommand plugs into the `resotherm` executable: each cmd_<name>.cpp
// defines add_<name>_command(), which declares its options on a CLI11
// subcommand and, when that subcommand is chosen, sets `run`. main() calls
// run() and maps what escapes it to the exit status (run_cli, cli.cpp;
// docs/cli-contract.md):
// 0 success, 1 bad data or a failed run, 2 bad usage.
#include <CLI/CLI.hpp>
#include <functional>

#include "resotherm/error.hpp"

namespace resotherm::app {

using Runner = std::function<int()>;

// Exit statuses of the command-line contract.
inline constexpr int exit_ok = 0;
inline constexpr int exit_data = 1;
inline constexpr int exit_usage = 2;

// Bad usage found after parsing (conflicting flags, say): a request that
// cannot be met, exit status 2.
using UsageError = RequestError;

// Sets `run` to `job` when `sub` is the subcommand chosen.
template <typename Job>
void on_run(CLI::App* sub, Runner& run, Job job) {
  sub->callback([&run, job] { run = job; });
}

void add_simulate_command(CLI::App& app, Runner& run);
void add_calibrate_command(CLI::App& app, Runner& run);
void add_compensate_command(CLI::App& app, Runner& run);
void add_stability_command(CLI::App& app, Runner& run);
void add_adev_command(CLI::App& app, Runner& run);
void add_fit_command(CLI::App& app, Runner& run);
void add_demo_command(CLI::App& app, Runner& run);
void add_report_command(CLI::App& app, Runner& run);
void add_export_command(CLI::App& app, Runner& run);
void add_batch_command(CLI::App& app, Runner& run);
void add_db_command(CLI::App& app, Runner& run);
void add_hat_command(CLI::App& app, Runner& run);
void add_noise_command(CLI::App& app, Runner& run);
void add_inspect_command(CLI::App& app, Runner& run);
void add_convert_command(CLI::App& app, Runner& run);

}  // namespace resotherm::app
