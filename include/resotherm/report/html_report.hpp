#pragma once
// The report a colleague opens anywhere: DIR/index.html, one self-contained
// file (figures inlined as SVG data URIs, CSS inline, nothing fetched; one
// small inline script marks each figure loaded, which the browser test
// reads). The SVGs, their data and gnuplot scripts stay beside it.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "resotherm/report/limits.hpp"

namespace resotherm::report {

struct Table {
  std::string caption;
  std::vector<std::string> header;             // column titles, units in them: "stability (°/h)"
  std::vector<std::vector<std::string>> rows;  // cells as text, already formatted
  std::string note;                            // a sentence under the table (definitions, τ)
  std::vector<std::vector<std::string>> hrefs; // optional, per row and cell: a link target, a URL ("" none)
};

struct FigureEntry {
  std::string svg_file;                 // file name inside DIR
  std::string caption;
  std::string script_file;              // NAME.gp beside it
  std::vector<std::string> data_files;  // NAME_SET.dat beside it
  // The same figure drawn for a narrow window (FigureLayout narrow), shown
  // instead of svg_file when the window is at most 700 px wide (empty: none).
  std::string narrow_svg_file;
};

struct Section {
  std::string heading;
  std::vector<std::string> paragraphs;  // plain text, escaped on output
  std::vector<Table> tables;
  std::vector<FigureEntry> figures;
  std::string preformatted;             // e.g. the model JSON (empty: none)
  // Above the paragraphs: one line per verdict against a limit.
  std::vector<Verdict> verdicts;
};

// A file the report names: linked (relative href) when it is beside the
// report, else named only.
struct FileLink {
  std::string label;  // "model", "chamber log", "run"
  std::string text;   // the name shown
  std::string href;   // a relative URL from DIR (text::url_path; empty: not beside the report, no link)
};

struct HtmlReport {
  std::string title = "resotherm report";
  std::string subtitle;
  // The header under the title: provenance (unit id, date, resotherm
  // version, input and its SHA-256), label → value, in order.
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<FileLink> files;          // the inputs, in the header
  std::vector<Section> sections;
  std::vector<std::string> commands;    // shell commands that reproduce the report
  std::string generator;                // "resotherm 0.1.0"
};

// RFC 4648 base64 (for the data URIs).
std::string base64(const std::string& bytes);

// The page; SVG files named by the figures are read from `dir`.
std::string render_html(const HtmlReport& report, const std::filesystem::path& dir);

// Writes DIR/index.html atomically; returns its path.
std::filesystem::path write_html_report(const HtmlReport& report, const std::filesystem::path& dir);

}  // namespace resotherm::report
