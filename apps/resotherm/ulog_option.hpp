#pragma once
// `--topic NAME[:INSTANCE]` on every command that reads a log: when its
// --input is a PX4 ULog, that topic instance is read into memory
// (workflow::read_ulog_topic) and the command's pipeline runs on it, its
// messages naming the log, topic and row.
#include <CLI/CLI.hpp>

#include <string>

#include "command.hpp"

namespace resotherm::app {

CLI::Option* add_topic_option(CLI::App& sub, std::string& topic);

}  // namespace resotherm::app
