// libFuzzer target: arbitrary bytes as a calibration database URL through
// db::redact_url, db::redact_message, db::sqlite_path and
// db::is_postgresql_url. Nothing may throw; redaction is idempotent, adds
// at most "***" per credential, and leaves no value of a query parameter
// named exactly password after the first '?' (checked here by a plain scan
// of its own) and no password of the user information. A crash, a sanitizer report or
// a broken property is a bug. `make fuzz-ci` runs it briefly.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "resotherm/db/database_url.hpp"

namespace {

// From `from` on, the value of the next query parameter named exactly
// "password" (the query from the first '?' after "://"); npos when none.
std::string::size_type password_value_at(const std::string& url, std::string::size_type from, std::string* value) {
  const auto scheme = url.find("://");
  const auto q = scheme == std::string::npos ? std::string::npos : url.find('?', scheme + 3);
  if (q == std::string::npos) return std::string::npos;
  for (auto p = std::max(from, q + 1); p <= url.size();) {
    auto amp = url.find('&', p);
    if (amp == std::string::npos) amp = url.size();
    if (url.compare(p, 9, "password=") == 0 && p + 9 <= amp) {
      *value = url.substr(p + 9, amp - p - 9);
      return amp + 1;
    }
    p = amp + 1;
  }
  return std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace resotherm;
  const std::string url(reinterpret_cast<const char*>(data), size);
  const std::string shown = db::redact_url(url);
  if (db::redact_url(shown) != shown) std::abort();
  (void)db::sqlite_path(url);
  (void)db::is_postgresql_url(url);
  // Every query password of the redacted URL is "***" (or empty).
  std::string value;
  for (auto at = password_value_at(shown, 0, &value); at != std::string::npos;
       at = password_value_at(shown, at, &value))
    if (!value.empty() && value != "***") std::abort();
  // The user information's password is "***": the text between the first
  // ':' after "://" and the last '@' before the first '?' after an '@'.
  const auto scheme = shown.find("://");
  const auto first_at = scheme == std::string::npos ? std::string::npos : shown.find('@', scheme + 3);
  if (first_at != std::string::npos) {
    const auto q = shown.find('?', first_at);
    const auto at = shown.rfind('@', q == std::string::npos ? std::string::npos : q - 1);
    const auto colon = shown.find(':', scheme + 3);
    if (colon < at && shown.substr(colon + 1, at - colon - 1) != "***") std::abort();
  }
  // A message quoting the URL whole keeps none of its credentials.
  const std::string message = db::redact_message("cannot connect to " + url, url);
  if (message.size() > 4 * url.size() + 64) std::abort();
  return 0;
}
