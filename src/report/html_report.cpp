#include "resotherm/report/html_report.hpp"

#include <cctype>
#include <fmt/core.h>
#include <fstream>
#include <sstream>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/text/escape.hpp"

namespace resotherm::report {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += alphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += "==";
  } else if (rest == 2) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

constexpr const char* style = R"(
body { font-family: system-ui, 'DejaVu Sans', sans-serif; color: #1a1a1a; margin: 0 auto; max-width: 1060px;
       padding: 1.5em 2em 4em; line-height: 1.45; overflow-wrap: anywhere; }
h1 { font-size: 1.7em; margin-bottom: 0.1em; }
h2 { font-size: 1.3em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.8em; }
.subtitle { color: #555; margin-top: 0; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 0.1em 1em; margin: 0.6em 0; font-size: 0.92em; }
dl.facts dt { color: #555; }
dl.facts dd { margin: 0; font-family: 'DejaVu Sans Mono', monospace; font-size: 0.95em; }
figure { margin: 1.2em 0; }
figure img { width: 100%; max-width: 100%; height: auto; border: 1px solid #ddd; display: block; box-sizing: border-box; }
/* Tap a figure to see it filling the window (a checkbox and its label: no script); tap again to close. */
input.zoom { position: absolute; opacity: 0; width: 1px; height: 1px; margin: 0; }
label.zoom-frame { display: block; cursor: zoom-in; }
input.zoom:focus-visible + label.zoom-frame { outline: 2px solid #1f5fa8; }
input.zoom:checked + label.zoom-frame { position: fixed; inset: 0; z-index: 10; margin: 0; background: #fff;
  overflow: auto; cursor: zoom-out; }
input.zoom:checked + label.zoom-frame img { width: 100vw; height: 100vh; max-width: none; object-fit: contain; border: 0; }
ul.verdicts { list-style: none; padding: 0; margin: 0.6em 0; }
ul.verdicts li { padding: 0.25em 0.6em; margin: 0.2em 0; border-radius: 3px; font-weight: 600; }
ul.verdicts li.pass { background: #e3f4e1; color: #1d5c1a; }
ul.verdicts li.fail { background: #fbe3e1; color: #8a1c12; }
ul.verdicts li.unmeasured { background: #f1f1f1; color: #444; }
figcaption { font-size: 0.92em; color: #333; margin-top: 0.3em; }
figcaption .files { color: #666; font-family: 'DejaVu Sans Mono', monospace; font-size: 0.9em; }
a { color: #1f5fa8; }
.table-wrap { overflow-x: auto; max-width: 100%; margin: 0.8em 0 0.3em; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; overflow-wrap: normal; }
caption { text-align: left; font-weight: 600; padding-bottom: 0.3em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.7em; text-align: left; }
td.num { text-align: right; white-space: nowrap; }
th { background: #f2f4f7; }
.note { font-size: 0.9em; color: #444; margin-top: 0.2em; }
pre { background: #f6f8fa; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto; font-size: 0.88em; overflow-wrap: normal; }
footer { margin-top: 3em; color: #666; font-size: 0.85em; }
@media (max-width: 600px) {
  body { padding: 0.8em 0.7em 3em; font-size: 16px; }
  h1 { font-size: 1.4em; }
  th, td { padding: 0.2em 0.45em; }
}
@page { size: A4; margin: 15mm 14mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 10pt; color: #000; }
  h2 { break-after: avoid; page-break-after: avoid; }
  figure, .table-wrap, tr { break-inside: avoid; page-break-inside: avoid; }
  figure img { max-height: 24cm; width: auto; max-width: 100%; border: none; }
  input.zoom { display: none; }
  ul.verdicts li { border: 1px solid #888; }
  .table-wrap { overflow: visible; }
  pre { white-space: pre-wrap; font-size: 7.5pt; }
  a { color: inherit; text-decoration: none; }
}
)";

// Marks each figure once it has decoded: data-loaded="yes", its natural
// size, and data-colour-fraction, the share of its pixels that are coloured
// (data curves are drawn in colour; axes, grid and text in grey), so that a
// headless browser's DOM dump shows every figure rendered with data in it.
constexpr const char* mark_script = R"(
function markFigure(img) {
  img.dataset.loaded = (img.complete && img.naturalWidth > 0) ? 'yes' : 'no';
  img.dataset.naturalWidth = img.naturalWidth;
  img.dataset.naturalHeight = img.naturalHeight;
  try {
    var c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    var g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    var d = g.getImageData(0, 0, c.width, c.height).data, n = 0;
    for (var k = 0; k < d.length; k += 4)
      if (Math.max(d[k], d[k + 1], d[k + 2]) - Math.min(d[k], d[k + 1], d[k + 2]) > 60) n++;
    img.dataset.colourFraction = (n / (c.width * c.height)).toFixed(5);
  } catch (e) { img.dataset.colourFraction = 'unknown'; }
}
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img.figure');
  var ok = 0;
  imgs.forEach(function (img) { markFigure(img); if (img.dataset.loaded === 'yes') ok++; });
  document.body.dataset.figures = imgs.length;
  document.body.dataset.figuresLoaded = ok;
  // The page's width as laid out, against the window's (a page wider than
  // its window scrolls sideways).
  document.body.dataset.scrollWidth = document.documentElement.scrollWidth;
  document.body.dataset.windowWidth = window.innerWidth;
});
)";

std::string read_svg(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::DataError(fmt::format("report: cannot read figure {}", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Numbers align right, words left.
bool looks_numeric(const std::string& cell) {
  if (cell.empty()) return false;
  const unsigned char c = static_cast<unsigned char>(cell[0]);
  return std::isdigit(c) || ((c == '-' || c == '+' || c == '.') && cell.size() > 1);
}

// `href`: a URL (its path parts already through text::url_path_part).
std::string link(const std::string& href, const std::string& shown) {
  return "<a href=\"" + text::html_attribute(href) + "\">" + text::html_text(shown) + "</a>";
}

// A file beside the page, linked by its name.
std::string file_link(const std::string& name) { return link(text::url_path_part(name), name); }

void render_table(std::string& out, const Table& t) {
  // In its own box: a table wider than a narrow window scrolls there, not the page.
  out += "<div class=\"table-wrap\"><table>\n";
  if (!t.caption.empty()) out += "<caption>" + text::html_text(t.caption) + "</caption>\n";
  out += "<tr>";
  for (const auto& h : t.header) out += "<th>" + text::html_text(h) + "</th>";
  out += "</tr>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    out += "<tr>";
    for (std::size_t c = 0; c < t.rows[r].size(); ++c) {
      const std::string& cell = t.rows[r][c];
      const std::string href = r < t.hrefs.size() && c < t.hrefs[r].size() ? t.hrefs[r][c] : "";
      out += (looks_numeric(cell) ? "<td class=\"num\">" : "<td>") +
             (href.empty() ? text::html_text(cell) : link(href, cell)) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</table></div>\n";
  if (!t.note.empty()) out += "<p class=\"note\">" + text::html_text(t.note) + "</p>\n";
}

void render_figure(std::string& out, const FigureEntry& f, const fs::path& dir, int index) {
  const std::string svg = read_svg(dir / f.svg_file);
  // Inlined, so the page stands alone; the narrow drawing in a narrow
  // window (screen only: a printed A4 page takes the wide one); a tap
  // fills the window with the figure, and the caption links the SVG.
  const std::string id = "zoom-" + std::to_string(index);
  out += "<figure>\n<input type=\"checkbox\" class=\"zoom\" id=\"" + id + "\" aria-label=\"enlarge the figure\">"
         "<label class=\"zoom-frame\" for=\"" + id + "\" title=\"tap to enlarge, tap again to close\"><picture>";
  if (!f.narrow_svg_file.empty())
    out += "<source media=\"screen and (max-width: 700px)\" srcset=\"data:image/svg+xml;base64," +
           base64(read_svg(dir / f.narrow_svg_file)) + "\">";
  out += "<img class=\"figure\" alt=\"" + text::html_attribute(f.caption) + "\" src=\"data:image/svg+xml;base64," + base64(svg) +
         "\"></picture></label>\n<figcaption>" + text::html_text(f.caption);
  out += "<br><span class=\"files\">full size: " + file_link(f.svg_file);
  if (!f.narrow_svg_file.empty()) out += " (narrow: " + file_link(f.narrow_svg_file) + ")";
  if (!f.script_file.empty()) out += " · restyle: " + file_link(f.script_file);
  for (const auto& d : f.data_files) out += " · " + file_link(d);
  out += "</span></figcaption>\n</figure>\n";
}

}  // namespace

std::string render_html(const HtmlReport& report, const fs::path& dir) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + text::html_text(report.title) + "</title>\n<style>" + style + "</style>\n</head>\n<body>\n";
  out += "<h1>" + text::html_text(report.title) + "</h1>\n";
  if (!report.subtitle.empty()) out += "<p class=\"subtitle\">" + text::html_text(report.subtitle) + "</p>\n";
  if (!report.facts.empty() || !report.files.empty()) {
    out += "<dl class=\"facts\">\n";
    for (const auto& [label, value] : report.facts)
      out += "<dt>" + text::html_text(label) + "</dt><dd>" + text::html_text(value) + "</dd>\n";
    for (const auto& f : report.files)
      out += "<dt>" + text::html_text(f.label) + "</dt><dd>" + (f.href.empty() ? text::html_text(f.text) : link(f.href, f.text)) +
             "</dd>\n";
    out += "</dl>\n";
  }
  int figure_index = 0;
  for (const auto& section : report.sections) {
    out += "<h2>" + text::html_text(section.heading) + "</h2>\n";
    if (!section.verdicts.empty()) {
      out += "<ul class=\"verdicts\">\n";
      for (const auto& v : section.verdicts) {
        const bool pass = v.status == Verdict::Status::pass, fail = v.status == Verdict::Status::fail;
        out += std::string("<li class=\"") + (pass ? "pass" : fail ? "fail" : "unmeasured") + "\">" +
               status_word(v.status) + " " + text::html_text(v.line) + "</li>\n";
      }
      out += "</ul>\n";
    }
    for (const auto& p : section.paragraphs) out += "<p>" + text::html_text(p) + "</p>\n";
    for (const auto& t : section.tables) render_table(out, t);
    for (const auto& f : section.figures) render_figure(out, f, dir, ++figure_index);
    if (!section.preformatted.empty()) out += "<pre>" + text::html_text(section.preformatted) + "</pre>\n";
  }
  if (!report.commands.empty()) {
    out += "<h2>Reproduce</h2>\n<p>These commands rebuild this report from its inputs; each figure can be "
           "restyled by editing its <code>.gp</code> script beside this file and running "
           "<code>gnuplot NAME.gp</code> in this folder.</p>\n<pre>";
    for (const auto& c : report.commands) out += text::html_text(c) + "\n";
    out += "</pre>\n";
  }
  out += "<footer>Generated by " + text::html_text(report.generator.empty() ? "resotherm" : report.generator) +
         ". Self-contained: opens offline, fetches nothing.</footer>\n";
  out += "<script>" + std::string(mark_script) + "</script>\n</body>\n</html>\n";
  return out;
}

fs::path write_html_report(const HtmlReport& report, const fs::path& dir) {
  const fs::path path = dir / "index.html";
  io::write_text_file(path.string(), render_html(report, dir));
  return path;
}

}  // namespace resotherm::report
