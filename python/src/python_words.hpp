#pragma once
// The library's messages name the command's options (--rate-col); a Python
// caller gave the function's arguments (rate_col). One rule turns the one
// into the other for every binding: the phrases of a short table first (an
// option with its value, or an option whose argument has another name),
// then every other "--option-name" as option_name.
#include <string>
#include <utility>

#include "resotherm/error.hpp"

namespace resotherm::python {

std::string python_words(std::string message);

// `f()` with the library's errors in Python's words, of the same kind
// (ValueError either way: module.cpp).
template <class F>
auto in_python_words(F&& f) {
  try {
    return f();
  } catch (const RequestError& e) {
    throw RequestError(python_words(e.what()));
  } catch (const DataError& e) {
    throw DataError(python_words(e.what()));
  }
}

// The function `f` with its errors in Python's words, to bind.
template <class R, class... A>
auto in_python_words_of(R (*f)(A...)) {
  return [f](A... a) -> R { return in_python_words([&] { return f(std::forward<A>(a)...); }); };
}

}  // namespace resotherm::python
