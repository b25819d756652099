#include "resotherm/db/database_url.hpp"

#include <algorithm>
#include <vector>

namespace resotherm::db {

namespace {

constexpr const char* hidden = "***";

std::string percent_decoded(const std::string& s) {
  const auto hex = [](char c) {
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool secret_parameter(const std::string& name) {
  const std::string n = percent_decoded(name);
  return n == "password" || n == "sslpassword";
}

// Where the credentials of `url` lie: [begin, end) byte ranges.
struct Range {
  std::size_t begin, end;
};

// The password parameters of the query starting at url[query] ('?').
void query_secrets(const std::string& url, std::size_t query, std::vector<Range>& out) {
  if (query == std::string::npos) return;
  for (std::size_t p = query + 1; p <= url.size();) {
    std::size_t amp = url.find('&', p);
    if (amp == std::string::npos) amp = url.size();
    const std::size_t eq = url.find('=', p);
    if (eq < amp && secret_parameter(url.substr(p, eq - p))) out.push_back({eq + 1, amp});
    p = amp + 1;
  }
}

// The user information ends at an '@' and the query starts at a '?', and
// a password may hold either: its range runs to the last '@' before the
// first '?' after an '@', and the query is read from the first '?' and
// from the first '?' after that '@' both. Ranges merged where they overlap.
std::vector<Range> secret_ranges(const std::string& url) {
  std::vector<Range> found;
  const std::size_t scheme = url.find("://");
  if (scheme == std::string::npos) return found;
  const std::size_t start = scheme + 3;
  const std::size_t first_at = url.find('@', start);
  std::size_t after_user = std::string::npos;
  if (first_at != std::string::npos) {
    const std::size_t q = url.find('?', first_at);
    const std::size_t at = url.rfind('@', q == std::string::npos ? std::string::npos : q - 1);
    const std::size_t colon = url.find(':', start);
    if (colon < at) found.push_back({colon + 1, at});
    after_user = url.find('?', at);
  }
  const std::size_t query = url.find('?', start);
  query_secrets(url, query, found);
  if (after_user != query) query_secrets(url, after_user, found);
  std::sort(found.begin(), found.end(), [](const Range& a, const Range& b) { return a.begin < b.begin; });
  std::vector<Range> out;
  for (const Range& r : found) {
    if (!out.empty() && r.begin <= out.back().end) out.back().end = std::max(out.back().end, r.end);
    else out.push_back(r);
  }
  return out;
}

}  // namespace

std::string sqlite_path(const std::string& url) {
  if (url.rfind("sqlite:", 0) != 0) return "";
  std::string path = url.substr(7);
  if (path.rfind("//", 0) == 0) path = path.substr(2);  // sqlite://PATH as well
  return path;
}

bool is_postgresql_url(const std::string& url) {
  return url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0;
}

std::string redact_url(const std::string& url) {
  // Hidden again until nothing changes: hiding may join the two readings
  // (a '&' or an '@' gone inside a hidden range), and what is shown must be
  // its own redaction. (Each pass only shortens or keeps the text outside
  // "***"; a few passes at most.)
  std::string shown = url;
  for (int pass = 0; pass < 16; ++pass) {
    std::string out;
    std::size_t from = 0;
    for (const Range& r : secret_ranges(shown)) {
      out += shown.substr(from, r.begin - from) + hidden;
      from = r.end;
    }
    out += shown.substr(from);
    if (out == shown) break;
    shown = std::move(out);
  }
  return shown;
}

std::string redact_message(std::string message, const std::string& url) {
  std::vector<std::string> secrets;
  for (const Range& r : secret_ranges(url)) {
    const std::string raw = url.substr(r.begin, r.end - r.begin);
    for (const std::string& s : {raw, percent_decoded(raw)})
      if (!s.empty()) secrets.push_back(s);
  }
  if (secrets.empty()) return message;
  // One pass, the longest secret first where several start at a byte: what
  // was put in is never searched again.
  std::sort(secrets.begin(), secrets.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const auto hit = std::find_if(secrets.begin(), secrets.end(),
                                  [&](const std::string& s) { return message.compare(i, s.size(), s) == 0; });
    if (hit == secrets.end()) {
      out += message[i++];
    } else {
      out += hidden;
      i += hit->size();
    }
  }
  return out;
}

}  // namespace resotherm::db
