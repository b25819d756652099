// gnuplot_figure: data + script beside the SVG, gnuplot run as a subprocess,
// every failure a DataError that says what to do.
#include "resotherm/report/gnuplot_figure.hpp"

#include <gtest/gtest.h>

#include "resotherm/io/data_error.hpp"
#include "support/cli.hpp"

using namespace resotherm;
using namespace resotherm::report;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;

namespace {
Figure line_figure() {
  Figure f;
  f.name = "line";
  f.caption = "A line";
  f.data.push_back({"points", {"x_s", "y_hz"}, {{0.0, 1.0, 2.0}, {0.1, 0.30000000000000004, 1e-300}}});
  f.body = "set xlabel 'x (s)'\nset ylabel 'y (Hz)'\nplot 'line_points.dat' using 1:2 with lines title 'y'\n";
  return f;
}
}  // namespace

TEST(GnuplotFigure, WritesDataScriptAndAnSvgThatGnuplotDrew) {
  const auto dir = scratch_dir();
  const auto rendered = render_figures({line_figure()}, dir);
  ASSERT_EQ(rendered.size(), 1u);
  const std::string svg = read_file(rendered[0].svg);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("Produced by GNUPLOT"), std::string::npos);
  EXPECT_NE(svg.find("x (s)"), std::string::npos);
  EXPECT_NE(svg.find("y (Hz)"), std::string::npos);
  // Numbers in shortest round-trip form, so a redraw uses exactly the data.
  EXPECT_EQ(read_file(dir / "line_points.dat"), "# x_s y_hz\n0 0.1\n1 0.30000000000000004\n2 1e-300\n");
  const std::string script = read_file(dir / "line.gp");
  EXPECT_NE(script.find("set terminal svg size 800,450"), std::string::npos);
  EXPECT_NE(script.find("set output 'line.svg'"), std::string::npos);
  // No gnuplot log left behind on success.
  EXPECT_FALSE(std::filesystem::exists(dir / "line.gp.log"));
}

TEST(GnuplotFigure, TheScriptRedrawsTheFigureFromItsFolder) {
  const auto dir = scratch_dir();
  render_figures({line_figure()}, dir);
  std::filesystem::remove(dir / "line.svg");
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot line.gp";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "line.svg"));
}

TEST(GnuplotFigure, AMissingGnuplotIsADataErrorThatSaysHowToInstallIt) {
  const auto dir = scratch_dir();
  try {
    render_figures({line_figure()}, dir, {.gnuplot = "/nonexistent/gnuplot"});
    FAIL() << "expected a DataError";
  } catch (const io::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot is not installed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
}

TEST(GnuplotFigure, AFailingScriptIsADataErrorNamingTheScriptAndGnuplotsMessage) {
  const auto dir = scratch_dir();
  Figure f = line_figure();
  f.body = "plot 'no_such_file.dat' using 1:2\n";
  try {
    render_figures({f}, dir);
    FAIL() << "expected a DataError";
  } catch (const io::DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("line.gp"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_file.dat"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

TEST(GnuplotFigure, ColumnsOfDifferentLengthAreRefused) {
  Figure f = line_figure();
  f.data[0].values[1].pop_back();
  EXPECT_THROW(render_figures({f}, scratch_dir()), io::DataError);
}

TEST(GnuplotQuote, DoublesSingleQuotes) {
  EXPECT_EQ(gnuplot_quote("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_quote("°/h"), "'°/h'");
}

TEST(GnuplotLine, KeepsAModelsTextOnOneLineOfTheScript) {
  // A newline would end the string or comment and start a command.
  EXPECT_EQ(gnuplot_quote("x\nsystem 'touch y'\n#"), "'x system ''touch y'' #'");
  EXPECT_EQ(gnuplot_line("a\r\tb\x7f"), "a  b ");
  EXPECT_EQ(gnuplot_line("ends in \\"), "ends in \\ ");  // not a continuation
}
