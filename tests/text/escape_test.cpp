// Every escaping context on one table of hostile strings: for each string,
// what must never come out of the function (the property), and for some
// the exact text.
#include "resotherm/text/escape.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace resotherm::text {
namespace {

const std::vector<std::string>& hostile() {
  static const std::vector<std::string> table = {
      "javascript:void(alert(1))",
      "JaVaScRiPt:alert(document.cookie)",
      "https://attacker.example/x",
      "//attacker.example",
      "file:///etc/passwd",
      "data:text/html,<script>alert(1)</script>",
      "#top",
      "unit?x=1",
      "100%",
      "%2e%2e",
      "it's \"quoted\"",
      "<script>alert(1)</script>",
      "<img src=x onerror=alert(1)>",
      "\" onmouseover=\"alert(1)",
      "a&amp;b",
      "\x1b[2J\x1b[H",                // clear screen
      "\x1b]0;owned\x07",             // set the window title
      "\x9b" "31m",                   // C1 CSI as a byte
      "\xc2\x9b" "31m",               // C1 CSI as UTF-8
      "bell\x07 back\x08 del\x7f",
      std::string("nul\0byte", 8),
      "/* comment",
      "end */ int evil;",
      "a*/b/*c",
      "?\?/",
      "?\?=define ?\?( ?\?) ?\?< ?\?> ?\?' ?\?! ?\?-",
      "tail\\",
      "line\nbreak",
      "carriage\rreturn",
      "tab\there",
      "\xff\xfe not UTF-8",
      "\xc0\xaf overlong",
      "\xed\xa0\x80 surrogate",
      "\xf4\x90\x80\x80 above U+10FFFF",
      "\xe2\x82",                     // cut short
      "°C µ Ω ✓",                     // valid UTF-8 stays
      "$(echo pwned) `echo x` ;|&",
      "-rf",
      "",
      std::string(100000, 'x') + "*/?\?/\x1b",
  };
  return table;
}

// RFC 3629 UTF-8, written independently of escape.cpp.
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = b < 0x80 ? 1 : b >= 0xC2 && b <= 0xDF ? 2 : b >= 0xE0 && b <= 0xEF ? 3 : b >= 0xF0 && b <= 0xF4 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? b : b & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (c & 0x3F);
    }
    if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
      return false;
    i += n;
  }
  return true;
}

// Any C0 control (but those allowed), DEL, or C1 control (U+0080-U+009F).
bool has_control(const std::string& s, const std::string& allowed = "") {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c < 0x20 || c == 0x7F) && allowed.find(static_cast<char>(c)) == std::string::npos) return true;
    if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
        static_cast<unsigned char>(s[i + 1]) <= 0x9F)
      return true;
  }
  return false;
}

std::string shown(const std::string& s) { return s.size() > 60 ? s.substr(0, 60) + "..." : s; }

void expect_html_safe(const std::string& in, const std::string& out, bool attribute) {
  SCOPED_TRACE(shown(in));
  EXPECT_EQ(out.find_first_of("<>\"'"), std::string::npos) << out;
  for (std::size_t at = out.find('&'); at != std::string::npos; at = out.find('&', at + 1)) {
    const std::string rest = out.substr(at, 6);
    EXPECT_TRUE(rest.rfind("&amp;", 0) == 0 || rest.rfind("&lt;", 0) == 0 || rest.rfind("&gt;", 0) == 0 ||
                rest.rfind("&quot;", 0) == 0 || rest.rfind("&#", 0) == 0)
        << rest;
  }
  EXPECT_FALSE(has_control(out, attribute ? "" : "\t\n"));
  EXPECT_TRUE(valid_utf8(out));
}

TEST(HtmlText, HostileStringsStayText) {
  for (const auto& s : hostile()) expect_html_safe(s, html_text(s), false);
  EXPECT_EQ(html_text("<script>alert('x')</script> & \"y\""),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;y&quot;");
  EXPECT_EQ(html_text("a\nb\tc\x1b[2J"), "a\nb\tc\xEF\xBF\xBD[2J");
  EXPECT_EQ(html_text("\xff°C"), "\xEF\xBF\xBD°C");
}

TEST(HtmlAttribute, HostileStringsStayOneValue) {
  for (const auto& s : hostile()) expect_html_safe(s, html_attribute(s), true);
  EXPECT_EQ(html_attribute("\" onmouseover=\"x\na"), "&quot; onmouseover=&quot;x&#10;a");
}

// %XX back to bytes.
std::string percent_decoded(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

TEST(UrlPathPart, HostileStringsStayOneRelativeSegment) {
  for (const auto& s : hostile()) {
    SCOPED_TRACE(shown(s));
    const std::string out = url_path_part(s);
    EXPECT_EQ(out.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~%"),
              std::string::npos)
        << out;
    EXPECT_EQ(percent_decoded(out), s);
  }
  EXPECT_EQ(url_path_part("javascript:void(0)"), "javascript%3Avoid%280%29");
  EXPECT_EQ(url_path_part("#a?b%c/d"), "%23a%3Fb%25c%2Fd");
  EXPECT_EQ(url_path_part("°"), "%C2%B0");
}

TEST(UrlPath, EachSegmentEncodedSlashesKept) {
  EXPECT_EQ(url_path("https:/x#y/index.html"), "https%3A/x%23y/index.html");
  EXPECT_EQ(url_path("../run 1.csv"), "../run%201.csv");
  EXPECT_EQ(url_path(""), "");
  EXPECT_EQ(url_path("/a"), "/a");
}

TEST(CComment, HostileStringsCannotEndOrNestTheComment) {
  for (const auto& s : hostile()) {
    SCOPED_TRACE(shown(s));
    const std::string out = c_comment(s);
    EXPECT_EQ(out.find("*/"), std::string::npos);
    EXPECT_EQ(out.find("/*"), std::string::npos);
    EXPECT_EQ(out.find("?\?"), std::string::npos);
    EXPECT_FALSE(has_control(out));
    EXPECT_TRUE(valid_utf8(out));
    EXPECT_TRUE(out.empty() || out.back() != '\\');
  }
  EXPECT_EQ(c_comment("a*/b/*c"), "a* /b/ *c");
  EXPECT_EQ(c_comment("?\?/"), "? ?/");
  EXPECT_EQ(c_comment("line\nbreak °C"), "line?break °C");
  EXPECT_EQ(c_comment("tail\\"), "tail");
}

// The C escapes c_string writes, undone.
std::string c_unescaped(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\') {
      out += s[i];
    } else if (s[i + 1] >= '0' && s[i + 1] <= '7') {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 3), nullptr, 8));
      i += 3;
    } else {
      out += s[++i];
    }
  }
  return out;
}

TEST(CString, HostileStringsStayInsideTheLiteral) {
  for (const auto& s : hostile()) {
    SCOPED_TRACE(shown(s));
    const std::string out = c_string(s);
    EXPECT_EQ(out.find("?\?"), std::string::npos);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto c = static_cast<unsigned char>(out[i]);
      EXPECT_TRUE(c >= 0x20 && c < 0x7F) << i;
      if (out[i] == '\\') ++i;  // the escaped character
      else EXPECT_NE(out[i], '"') << i;
    }
    EXPECT_EQ(c_unescaped(out), s);
  }
  EXPECT_EQ(c_string("a\"b\\c?\?/\n1"), "a\\\"b\\\\c\\?\\?/\\0121");
}

TEST(Terminal, HostileStringsCannotControlTheTerminal) {
  for (const auto& s : hostile()) {
    SCOPED_TRACE(shown(s));
    const std::string out = terminal(s);
    EXPECT_FALSE(has_control(out));
    EXPECT_TRUE(valid_utf8(out));
  }
  EXPECT_EQ(terminal("\x1b[2J\x1b]0;t\x07 °C"), "?[2J?]0;t? °C");
  EXPECT_EQ(terminal("\xc2\x9b" "31m\xff"), "?31m?");
}

// What /bin/sh makes of the word: printf '%s' WORD.
std::string through_shell(const std::string& word) {
  FILE* p = ::popen(("printf '%s' " + word).c_str(), "r");
  if (!p) return "(popen failed)";
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ::pclose(p);
  return out;
}

TEST(ShellWord, HostileStringsComeBackFromTheShellAsTheyWere) {
  for (const auto& s : hostile()) {
    if (s.find('\0') != std::string::npos) continue;  // no command line holds a NUL
    SCOPED_TRACE(shown(s));
    EXPECT_EQ(through_shell(shell_word(s)), s);
  }
  EXPECT_EQ(shell_word("plain/file-1.csv"), "plain/file-1.csv");
  EXPECT_EQ(shell_word("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_word(""), "''");
}

}  // namespace
}  // namespace resotherm::text
