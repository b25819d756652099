#pragma once
// The message of what `job` throws, or "" when it throws nothing: for tests
// that pin a message word for word.
#include <exception>
#include <functional>
#include <string>

namespace resotherm::test {

inline std::string error_of(const std::function<void()>& job) {
  try {
    job();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace resotherm::test
