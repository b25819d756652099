#pragma once
// An option that takes one of a few names and stores what the name stands
// for (--stat, --kind, --missing, --axis). A wrong name is bad usage when the
// options are parsed: "--kind must be rate or angle, not 'x'".
#include <CLI/CLI.hpp>

#include <fmt/core.h>
#include <string>
#include <utility>
#include <vector>

namespace resotherm::app {

template <typename T>
using Choices = std::vector<std::pair<std::string, T>>;

template <typename T>
CLI::Option* add_choice_option(CLI::App& sub, const std::string& name, T& target, Choices<T> choices,
                               const std::string& help) {
  std::string list, shown;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].first;
    if (choices[i].second == target) shown = choices[i].first;
  }
  auto store = [&target, name, list, choices](const std::string& s) {
    for (const auto& [n, v] : choices)
      if (n == s) {
        target = v;
        return;
      }
    throw CLI::ValidationError(fmt::format("{} must be {}, not '{}'", name, list, s));
  };
  return sub.add_option_function<std::string>(name, store, help)->default_str(shown);
}

}  // namespace resotherm::app
