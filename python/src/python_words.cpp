// Options as Python arguments (python_words.hpp).
#include "python_words.hpp"

#include <string_view>
#include <utility>

namespace resotherm::python {

namespace {

constexpr bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
constexpr bool is_word(char c) { return is_lower(c) || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-'; }

// Phrases the plain rule would get wrong: an option with its value (the
// argument takes the value's Python spelling), an option named otherwise in
// Python, and a hint at an option Python has no counterpart of.
constexpr std::pair<std::string_view, std::string_view> phrases[] = {
    {"--stat gradev", "stat='gradev'"}, {"--stat ohdev", "stat='ohdev'"},
    {"adev --missing skip", "missing='skip'"}, {"--missing skip", "missing='skip'"},
    {"--kind angle", "data_type='phase'"}, {"--col a,b,c", "col"},
    {"--topic NAME[:INSTANCE]", "topic='NAME[:INSTANCE]'"}, {" (or --db for a fleet report)", ""}};
constexpr std::pair<std::string_view, std::string_view> renamed[] = {{"tau", "tau_s"}, {"out", "out_dir"}};

}  // namespace

std::string python_words(std::string message) {
  for (const auto& [phrase, words] : phrases)
    for (std::size_t at = message.find(phrase); at != std::string::npos; at = message.find(phrase, at + words.size()))
      message.replace(at, phrase.size(), words);
  std::string out;
  out.reserve(message.size());
  for (std::size_t i = 0; i < message.size();) {
    // "--" then a lower-case letter, starting a word: an option.
    const bool option = message.compare(i, 2, "--") == 0 && i + 2 < message.size() && is_lower(message[i + 2]) &&
                        (i == 0 || !is_word(message[i - 1]));
    if (!option) {
      out += message[i++];
      continue;
    }
    std::size_t end = i + 2;
    while (end < message.size() && (is_lower(message[end]) || message[end] == '-')) ++end;
    while (message[end - 1] == '-') --end;  // a name ends on a letter
    std::string name = message.substr(i + 2, end - i - 2);
    for (char& c : name)
      if (c == '-') c = '_';
    for (const auto& [option_name, argument] : renamed)
      if (name == option_name) name = argument;
    out += name;
    i = end;
  }
  return out;
}

}  // namespace resotherm::python
