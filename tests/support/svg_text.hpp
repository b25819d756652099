#pragma once
// The text of a gnuplot SVG as approximate boxes, for overlap checks: each
// <text> sits in a <g transform="translate(x,y) [rotate(270)]" font-size=..
// text-anchor=..>; key entries sit inside a <g id="gnuplot_plot_N"> group,
// every other text (title, axis labels, tic labels) outside one. The box of
// a text of n characters at font size s is 0.6·s·n wide (DejaVu Sans
// averages ~0.55–0.6 em) and spans the baseline −0.8·s … +0.25·s.
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace resotherm::test {

struct TextBox {
  std::string text;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // SVG pixels, y down
  bool in_key = false;                    // inside a plot's group: a key entry
};

inline bool overlap(const TextBox& a, const TextBox& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

inline std::size_t utf8_chars(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++n;
  return n;
}

// The text of one <text>…</text>: tags stripped, entities counted as one character.
inline std::string plain_text(const std::string& inner) {
  std::string out;
  bool tag = false;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    const char c = inner[i];
    if (c == '<') tag = true;
    else if (c == '>') tag = false;
    else if (!tag) {
      if (c == '&') {
        const auto semi = inner.find(';', i);
        if (semi != std::string::npos) i = semi;
        out += '?';
      } else {
        out += c;
      }
    }
  }
  const auto first = out.find_first_not_of(' ');
  const auto last = out.find_last_not_of(' ');
  return first == std::string::npos ? "" : out.substr(first, last - first + 1);
}

inline double attr_number(const std::string& tag, const std::string& name, double fallback) {
  const auto at = tag.find(name + "=\"");
  if (at == std::string::npos) return fallback;
  return std::strtod(tag.c_str() + at + name.size() + 2, nullptr);
}

inline std::vector<TextBox> svg_text_boxes(const std::string& svg) {
  std::vector<TextBox> boxes;
  // Open <g> groups: whether each is a plot group.
  std::vector<bool> groups;
  std::string last_g;  // the latest <g ...> tag with a transform
  std::size_t pos = 0;
  while ((pos = svg.find('<', pos)) != std::string::npos) {
    const auto end = svg.find('>', pos);
    if (end == std::string::npos) break;
    const std::string tag = svg.substr(pos, end - pos + 1);
    if (tag.rfind("<g", 0) == 0 && (tag.size() > 2 && (tag[2] == ' ' || tag[2] == '>'))) {
      const bool self_closing = tag.size() >= 2 && tag[tag.size() - 2] == '/';
      if (!self_closing) groups.push_back(tag.find("id=\"gnuplot_plot_") != std::string::npos);
      if (tag.find("transform=\"translate(") != std::string::npos) last_g = tag;
    } else if (tag.rfind("</g", 0) == 0) {
      if (!groups.empty()) groups.pop_back();
    } else if (tag.rfind("<text", 0) == 0) {
      const auto close = svg.find("</text>", end);
      if (close == std::string::npos) break;
      TextBox b;
      b.text = plain_text(svg.substr(end + 1, close - end - 1));
      b.in_key = std::find(groups.begin(), groups.end(), true) != groups.end();
      const auto tr = last_g.find("translate(");
      if (!b.text.empty() && tr != std::string::npos) {
        char* rest = nullptr;
        const double x = std::strtod(last_g.c_str() + tr + 10, &rest);
        const double y = std::strtod(rest + 1, nullptr);
        const double size = attr_number(last_g, "font-size", 12.0);
        const bool rotated = last_g.find("rotate(270)") != std::string::npos;
        const double width = 0.6 * size * static_cast<double>(utf8_chars(b.text));
        const std::string anchor = last_g.find("text-anchor=\"end\"") != std::string::npos      ? "end"
                                   : last_g.find("text-anchor=\"middle\"") != std::string::npos ? "middle"
                                                                                                 : "start";
        const double along0 = anchor == "end" ? -width : anchor == "middle" ? -width / 2 : 0.0;
        if (!rotated) {
          b.x0 = x + along0;
          b.x1 = b.x0 + width;
          b.y0 = y - 0.8 * size;
          b.y1 = y + 0.25 * size;
        } else {
          // Reading upwards: the text runs along −y from the anchor.
          b.y1 = y - along0;
          b.y0 = b.y1 - width;
          b.x0 = x - 0.8 * size;
          b.x1 = x + 0.25 * size;
        }
        boxes.push_back(b);
      }
      pos = close;
      continue;
    }
    pos = end + 1;
  }
  return boxes;
}

// Key entries whose box meets that of a title, axis label or tic label.
inline std::vector<std::string> key_label_overlaps(const std::string& svg) {
  const auto boxes = svg_text_boxes(svg);
  std::vector<std::string> hits;
  for (const auto& k : boxes) {
    if (!k.in_key) continue;
    for (const auto& l : boxes)
      if (!l.in_key && overlap(k, l)) hits.push_back("key '" + k.text + "' over label '" + l.text + "'");
  }
  return hits;
}

}  // namespace resotherm::test
