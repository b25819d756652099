#pragma once
// Text from outside (file names, unit ids, model strings, URLs) made safe
// for the one place it is written, one function per context. Every string
// that reaches one of these contexts goes through its function here, and
// through no other escaping: tests/text/escape_test.cpp runs each on the
// same table of hostile strings.
//
// Bytes that are not UTF-8 (RFC 3629: overlong forms, surrogates and code
// points above U+10FFFF included) never pass through as they are: each is
// shown as '?' or U+FFFD, or is percent-encoded in a URL.
#include <string>
#include <string_view>

namespace resotherm::text {

// HTML text between tags (HTML5 §13.1.3): & < > " ' as character
// references; control characters other than tab and line feed, and bytes
// that are not UTF-8, as U+FFFD.
std::string html_text(std::string_view text);

// A double- or single-quoted HTML attribute value: as html_text, and tab,
// line feed and carriage return as references, so that the value stays on
// one line.
std::string html_attribute(std::string_view text);

// One segment of a relative URL path (RFC 3986 §3.3): every byte but the
// unreserved ones (A-Z a-z 0-9 - . _ ~) as %XX, so that '/', ':' (a scheme
// when in the first segment: "javascript:"), '#', '?' and '%' stay part of
// the name. "." and ".." are dot segments however written (WHATWG URL
// §4.1): callers refuse those names (db::unit_id_problem does).
std::string url_path_part(std::string_view part);

// A relative path ('/'-separated, as fs::path::generic_string() gives it)
// as a URL path: each segment through url_path_part. A path starting with
// '/' keeps it; "" stays "".
std::string url_path(std::string_view path);

// Text inside a C comment (/* ... */, C99 §6.4.9), on one line: "*/" and
// "/*" broken apart (the first ends the comment, the second warns under
// -Wcomment), "??" broken apart (trigraphs, C99 §5.2.1.1: "??/" is a
// backslash), a trailing backslash removed, line breaks and other control
// characters, and bytes that are not UTF-8, as '?'.
std::string c_comment(std::string_view text);

// The characters between the quotes of a C string literal (C99 §6.4.5):
// \ " ? (trigraphs) escaped, control characters and bytes outside ASCII as
// three-digit octal escapes (never cut short by a following digit).
std::string c_string(std::string_view text);

// Text for a terminal: C0 and C1 control characters (ESC sequences, CSI,
// OSC: clear screen, set title) and DEL, and bytes that are not UTF-8, as
// '?', so that the text cannot move the cursor or run a terminal command.
std::string terminal(std::string_view text);

// One word of a POSIX shell command line (IEEE Std 1003.1, 2.2.3): as it
// is when it holds only characters no shell treats specially, else in
// single quotes (a quote as '\''). "" is ''.
std::string shell_word(std::string_view word);

}  // namespace resotherm::text
