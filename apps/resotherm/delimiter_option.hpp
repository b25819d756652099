#pragma once
// --delimiter, on every command that reads a CSV. The value is checked when
// the options are parsed, so a bad one is bad usage (exit 2), before any
// file is opened.
#include <CLI/CLI.hpp>
#include <string>

#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"

namespace resotherm::app {

inline CLI::Option* add_delimiter_option(CLI::App& sub, std::string& delimiter, const std::string& of = "CSV") {
  return sub
      .add_option("--delimiter", delimiter,
                  of + " delimiter: ',', ';', 'tab' or '|' (default: from a sep= line, else detected from the header)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              (void)io::delimiter_option(text);
              return {};
            } catch (const RequestError& e) {
              std::string why = e.what();  // "--delimiter must be ...": CLI11 names the option itself
              const std::string own = "--delimiter ";
              return why.rfind(own, 0) == 0 ? why.substr(own.size()) : why;
            }
          },
          "DELIMITER"));
}

}  // namespace resotherm::app
