#pragma once
// A figure as gnuplot draws it: data files plus a script, both kept in the
// report folder so that a user can restyle the figure and redraw it with
// `cd DIR && gnuplot NAME.gp`. The SVG comes from gnuplot's svg terminal,
// never from hand-written SVG (docs/architecture.md).
//
// The library runs gnuplot as a subprocess (working directory DIR, so the
// script refers to its data by bare file name) and never prints: a missing
// gnuplot or a failed script is an io::DataError.
#include <filesystem>
#include <string>
#include <vector>

namespace resotherm::report {

// One table of numbers, written as NAME_SET.dat: a "# col col ..." header,
// then whitespace-separated rows in shortest round-trip form.
struct DataSet {
  std::string name;                          // set name, a file-name word
  std::vector<std::string> columns;          // column names with units, e.g. "temp_c"
  std::vector<std::vector<double>> values;   // values[c] is column c; equal lengths
  std::size_t rows() const noexcept { return values.empty() ? 0 : values.front().size(); }
};

struct Figure {
  std::string name;                // file stem: NAME.gp, NAME.svg, NAME_SET.dat
  std::string caption;             // one sentence for the report
  std::vector<DataSet> data;
  std::string body;                // gnuplot commands after terminal and output
  int width_px = 800;              // SVG size; shown at this width it is legible
  int height_px = 450;
  std::string font;                // svg terminal font; empty: RenderOptions::font
};

// File name of a figure's data set ("thermometer_plateaus.dat").
std::string data_file_name(const std::string& figure, const std::string& set);

struct RenderOptions {
  std::string gnuplot = "gnuplot";  // program to run (looked up on PATH)
  std::string font = "sans,12";     // svg terminal font
};

struct RenderedFigure {
  std::filesystem::path svg;                 // DIR/NAME.svg
  std::filesystem::path script;              // DIR/NAME.gp
  std::vector<std::filesystem::path> data;   // DIR/NAME_SET.dat
};

// The full script: terminal, output, then the body.
std::string gnuplot_script(const Figure& figure, const RenderOptions& options = {});

// Writes the data files and the scripts into `dir` (which must exist), then
// runs one gnuplot per figure, all at once, and waits for them. DataError
// if gnuplot is missing, fails, or leaves no SVG.
std::vector<RenderedFigure> render_figures(const std::vector<Figure>& figures, const std::filesystem::path& dir,
                                           const RenderOptions& options = {});

// Text made safe for one line of a gnuplot script: control characters
// become spaces (a newline from a model's rate unit would end the comment
// or string and start a command gnuplot runs, `system` included), and a
// final backslash, which would continue the line, is followed by a space.
std::string gnuplot_line(const std::string& text);

// Quotes text for a gnuplot single-quoted string ('' doubles a quote; no
// substitution inside), on one line as gnuplot_line makes it.
std::string gnuplot_quote(const std::string& text);

}  // namespace resotherm::report
