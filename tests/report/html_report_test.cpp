// The HTML report is one self-contained file: figures as data URIs, CSS
// inline, nothing fetched from anywhere.
#include "resotherm/report/html_report.hpp"

#include <gtest/gtest.h>

#include <regex>

#include "resotherm/io/data_error.hpp"

#include "resotherm/report/gnuplot_figure.hpp"
#include "support/cli.hpp"

using namespace resotherm::report;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

TEST(Base64, MatchesTheRfc4648TestVectors) {
  // RFC 4648 §10.
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(HtmlReport, InlinesFiguresAndFetchesNothing) {
  const auto dir = scratch_dir();
  write_file(dir / "a.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"><path d='M0,0 L1,1'/></svg>");
  HtmlReport r;
  r.title = "Gyro <7>";
  Section s;
  s.heading = "Stability";
  s.paragraphs = {"before & after"};
  s.tables.push_back({"Bias stability", {"rate", "stability (°/h)"}, {{"before", "3.1"}, {"after", "1.0"}}, "τ = 10 s"});
  s.figures.push_back({"a.svg", "Allan deviation", "a.gp", {"a_curve1.dat"}});
  s.preformatted = "{\"k_hz_per_c\": 0.0536}";
  r.sections.push_back(s);
  r.commands = {"resotherm report --model m.json --run r.csv --out rep"};
  const auto path = write_html_report(r, dir);
  const std::string html = read_file(path);
  EXPECT_EQ(path.filename(), "index.html");
  EXPECT_NE(html.find("<title>Gyro &lt;7&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<th>stability (°/h)</th>"), std::string::npos);
  EXPECT_NE(html.find("before &amp; after"), std::string::npos);
  EXPECT_NE(html.find("resotherm report --model m.json --run r.csv --out rep"), std::string::npos);
  EXPECT_NE(html.find("{&quot;k_hz_per_c&quot;: 0.0536}"), std::string::npos);
  // The figure is the SVG itself, base64 in a data URI.
  EXPECT_NE(html.find("src=\"data:image/svg+xml;base64," + base64(read_file(dir / "a.svg")) + "\""),
            std::string::npos);
  // Nothing that a browser would fetch: no external src/href, no <link>, no
  // script with a src.
  EXPECT_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=\s*["']?(https?:|//|file:))")));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*src)")));
  EXPECT_EQ(html.find("@import"), std::string::npos);
}

TEST(HtmlReport, AMissingFigureFileIsADataError) {
  const auto dir = scratch_dir();
  HtmlReport r;
  Section s;
  s.figures.push_back({"missing.svg", "x", "", {}});
  r.sections.push_back(s);
  EXPECT_THROW(render_html(r, dir), resotherm::io::DataError);
}

TEST(HtmlReport, TablesScrollInTheirOwnBoxFiguresScaleAndThePagePrintsOnA4) {
  const auto dir = scratch_dir();
  write_file(dir / "a.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"><path d='M0,0 L1,1'/></svg>");
  HtmlReport r;
  Section s;
  s.tables.push_back({"t1", {"a"}, {{"1"}}, ""});
  s.tables.push_back({"t2", {"b"}, {{"2"}}, ""});
  s.figures.push_back({"a.svg", "Allan deviation", "a.gp", {"a_curve1.dat"}});
  r.sections.push_back(s);
  const std::string html = render_html(r, dir);
  // Every table inside a scrolling box.
  std::size_t tables = 0, wrapped = 0;
  for (auto p = html.find("<table>"); p != std::string::npos; p = html.find("<table>", p + 1)) {
    ++tables;
    wrapped += html.rfind("<div class=\"table-wrap\">", p) == p - 24;
  }
  EXPECT_EQ(tables, 2u);
  EXPECT_EQ(wrapped, 2u);
  EXPECT_TRUE(std::regex_search(html, std::regex(R"(\.table-wrap \{[^}]*overflow-x: auto)")));
  EXPECT_TRUE(std::regex_search(html, std::regex(R"(figure img \{[^}]*max-width: 100%[^}]*height: auto)")));
  EXPECT_NE(html.find("@media print"), std::string::npos);
  EXPECT_NE(html.find("@page { size: A4"), std::string::npos);
  // A tap on a figure fills the window with it (checkbox and label, no
  // script); the caption links the SVG full size, its script and data.
  EXPECT_NE(html.find("<input type=\"checkbox\" class=\"zoom\" id=\"zoom-1\""), std::string::npos);
  EXPECT_NE(html.find("<label class=\"zoom-frame\" for=\"zoom-1\""), std::string::npos);
  EXPECT_TRUE(std::regex_search(html, std::regex(R"(input\.zoom:checked \+ label\.zoom-frame \{[^}]*position: fixed)")));
  EXPECT_NE(html.find("full size: <a href=\"a.svg\">a.svg</a>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"a.gp\">a.gp</a>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"a_curve1.dat\">a_curve1.dat</a>"), std::string::npos);
}

TEST(HtmlReport, TheHeaderHoldsTheProvenanceAndLinksOnlyFilesBesideTheReport) {
  const auto dir = scratch_dir();
  HtmlReport r;
  r.facts = {{"unit", "SN-0042"}, {"calibrated", "2026-12-15T10:00:00Z"}};
  r.files = {{"model", "../model.json", "../model.json"}, {"run", "/elsewhere/run.csv", ""}};
  const std::string html = render_html(r, dir);
  EXPECT_NE(html.find("<dt>unit</dt><dd>SN-0042</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>calibrated</dt><dd>2026-12-15T10:00:00Z</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>model</dt><dd><a href=\"../model.json\">../model.json</a></dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>run</dt><dd>/elsewhere/run.csv</dd>"), std::string::npos);
}
