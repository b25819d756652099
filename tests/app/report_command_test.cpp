// `resotherm report`: the files a colleague gets, the numbers in them scored
// against the fixture's truth, and the contract for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "report_fixture.hpp"
#include "support/cli.hpp"
#include "support/svg_text.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

namespace {
std::string report_args(const FixtureFiles& f, const fs::path& out) {
  return "report --model '" + f.model.string() + "' --chamber '" + f.chamber.string() + "' --run '" + f.run.string() +
         "' --out '" + out.string() + "'";
}
// Where line 4's freq_hz cell of a fixture run starts: {line start, cell}.
std::pair<std::size_t, std::size_t> line4_freq_cell(const std::string& run) {
  const auto row = run.find('\n', run.find('\n', run.find('\n') + 1) + 1) + 1;
  return {row, run.find(',', run.find(',', row) + 1) + 1};
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}
// Every href="…" of the page, %XX decoded.
std::vector<std::string> hrefs(const std::string& html) {
  std::vector<std::string> out;
  for (auto p = html.find("href=\""); p != std::string::npos; p = html.find("href=\"", p + 1)) {
    const auto begin = p + 6;
    const std::string raw = html.substr(begin, html.find('"', begin) - begin);
    std::string decoded;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '%' && i + 2 < raw.size()) {
        decoded += static_cast<char>(std::stoi(raw.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        decoded += raw[i];
      }
    }
    out.push_back(decoded);
  }
  return out;
}
// The rows of a .dat file, column `c`.
std::vector<double> dat_column(const fs::path& path, std::size_t c) {
  std::ifstream in(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double x = 0;
    for (std::size_t i = 0; i <= c && row >> x; ++i) {
    }
    v.push_back(x);
  }
  return v;
}
}  // namespace

TEST(ReportCommand, WritesIndexWithEveryFigureAndTheFilesToRestyleThem) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  const auto out = dir / "rep";
  const auto r = run_resotherm(report_args(f, out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "stderr is not a terminal: no progress bar";
  EXPECT_NE(r.out.find("5 figures"), std::string::npos) << r.out;
  const std::string html = read_file(out / "index.html");
  EXPECT_EQ(count(html, "<img class=\"figure\""), 5u);
  for (const char* name : {"thermometer", "bias", "run", "adev", "comparison"}) {
    EXPECT_TRUE(fs::exists(out / (std::string(name) + ".svg"))) << name;
    EXPECT_TRUE(fs::exists(out / (std::string(name) + ".gp"))) << name;
  }
  EXPECT_TRUE(fs::exists(out / "adev_curve1.dat"));
  // Tables with units, the model, and the command that reproduces it.
  EXPECT_NE(html.find("stability 1σ (°/h)"), std::string::npos);
  EXPECT_NE(html.find("Hz/°C"), std::string::npos);
  EXPECT_NE(html.find("&quot;k_hz_per_c&quot;: 0.0536"), std::string::npos);
  EXPECT_NE(html.find("resotherm report --model"), std::string::npos);
  // No staging folder left behind.
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().filename().string().rfind(".staging-", 0), 0u);
}

TEST(ReportCommand, StabilityAfterCompensationMatchesTheNoiseLeftInTheFixture) {
  // The fixture's rate is q(T_resonator) + white noise of 5 °/h at 1 Hz; the
  // model is the true one and T̂ tracks the resonator to 2e-4/0.0536 ≈ 4 mK,
  // so after compensation the 10 s averages scatter by 5/√10 ≈ 1.58 °/h
  // (±3 % for 2160 windows: 1/√(2·2160)); before, the ±3 °C swing of the
  // bias dominates (tens of °/h).
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  const auto r = run_resotherm(report_args(f, dir / "rep"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(τ = 10 s: ([0-9.e+-]+) → ([0-9.e+-]+) °/h)"))) << r.out;
  const double before = std::stod(m[1]), after = std::stod(m[2]);
  EXPECT_NEAR(after, 5.0 / std::sqrt(10.0), 0.1);
  EXPECT_GT(before, 30.0);
  // The ideal (truth) and the sensorless rows agree to the noise; the case
  // sensor, lagging 300 s behind the ambient, does worse.
  const std::string html = read_file(dir / "rep" / "index.html");
  EXPECT_NE(html.find("after, case sensor"), std::string::npos);
  EXPECT_NE(html.find("after, ideal (true bias removed)"), std::string::npos);
  // The fitted noise model with its intervals: after compensation N is the
  // fixture's 5 °/h·√s = 5/60 °/√h, within 3 % and inside its 95 % interval.
  ASSERT_NE(html.find("Noise model fitted to the whole Allan variance curve, with 95 % intervals"), std::string::npos);
  ASSERT_TRUE(std::regex_search(
      html, m,
      std::regex(R"(<td>N, angle random walk</td><td[^>]*>[^<]*</td><td class="num">([0-9.e+-]+) \[([0-9.e+-]+), ([0-9.e+-]+)\]</td><td>deg/sqrt\(h\)</td>)")))
      << html;
  const double n_true = 5.0 / 60.0, n = std::stod(m[1]), lo = std::stod(m[2]), hi = std::stod(m[3]);
  EXPECT_NEAR(n / n_true, 1.0, 0.03);
  EXPECT_LE(lo, n_true);
  EXPECT_GE(hi, n_true);
  EXPECT_LT(lo, n);
  EXPECT_GT(hi, n);
  EXPECT_NE(html.find("<td>σ_min, the curve&#39;s minimum</td>"), std::string::npos);
}

TEST(ReportCommand, AModelAloneWithAChamberLogGivesTheCalibrationFigures) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  const auto r = run_resotherm("report --model '" + f.model.string() + "' --chamber '" + f.chamber.string() +
                               "' --out '" + (dir / "rep").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "rep" / "index.html");
  EXPECT_EQ(count(html, "<img class=\"figure\""), 2u);
  EXPECT_FALSE(fs::exists(dir / "rep" / "adev.svg"));
}

// A die-sensor model: the run is compensated from the model's sensor column
// (as `compensate` does it), the bias drawn against the sensor temperature,
// and the captions say so (not T̂ = (f − f0)/k).
TEST(ReportCommand, DrawsADieSensorModelAgainstItsSensorTemperature) {
  const auto dir = scratch_dir();
  const std::string cal = (dir / "cal.csv").string(), run = (dir / "run.csv").string(), model = (dir / "m.json").string();
  ASSERT_EQ(run_resotherm("simulate --scenario mems-die-sensor --out '" + cal + "'").status, 0);
  ASSERT_EQ(run_resotherm("simulate --scenario mems-die-sensor --seed 2 --out '" + run + "'").status, 0);
  auto r = run_resotherm("calibrate --input '" + cal + "' --sensor-col die_temp_c --rate-col rate_dps --out '" + model +
                         "' --report '" + (dir / "cal_rep").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string cal_html = read_file(dir / "cal_rep" / "index.html");
  EXPECT_GE(count(cal_html, "<img class=\"figure\""), 1u);  // the bias against the sensor temperature
  EXPECT_TRUE(fs::exists(dir / "cal_rep" / "bias.svg"));
  EXPECT_NE(cal_html.find("T the sensor temperature (die_temp_c)"), std::string::npos);

  r = run_resotherm("report --model '" + model + "' --run '" + run + "' --out '" + (dir / "rep").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "rep" / "index.html");
  EXPECT_NE(html.find("after compensation (die sensor)"), std::string::npos);
  EXPECT_EQ(html.find("T̂ from the resonance frequency"), std::string::npos);
  // The same compensation as `compensate` with the sensor column: the same stability.
  const auto c = run_resotherm("compensate --model '" + model + "' --input '" + run +
                               "' --rate-col rate_dps --sensor-col die_temp_c --out '" + (dir / "comp.csv").string() + "'");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto s = run_resotherm("stability --input '" + (dir / "comp.csv").string() + "' --col rate_comp --unit dps --json");
  ASSERT_EQ(s.status, 0) << s.err;
  const double after = nlohmann::json::parse(s.out)["stability"].get<double>();
  const auto at = r.out.find("→ ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NEAR(std::strtod(r.out.c_str() + at + std::strlen("→ "), nullptr), after, 1e-3 * after) << r.out;
}

TEST(ReportCommand, ABadCellIsOneLineNamingFileLineColumnAndLeavesOutUntouched) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  std::string run = read_file(f.run);
  const auto [third_row, cell] = line4_freq_cell(run);
  run.insert(cell, 1, 'x');
  const std::string where = ":4:" + std::to_string(cell - third_row + 1) + ": column 'freq_hz'";
  write_file(f.run, run);
  const auto out = dir / "rep";
  fs::create_directories(out);
  write_file(out / "index.html", "old report");
  const auto r = run_resotherm(report_args(f, out));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(f.run.string() + where), std::string::npos) << r.err;
  EXPECT_EQ(count(r.err, "\n"), 1u) << r.err;
  EXPECT_EQ(read_file(out / "index.html"), "old report");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 1u) << "nothing else written";
}

// The command names its options; Python's report() names its arguments for
// the same checks (tests/python/test_api.py).
TEST(ReportCommand, AMissingModelOrInputIsBadUsageNamingTheOptions) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  auto r = run_resotherm("report --chamber '" + f.chamber.string() + "' --out '" + (dir / "rep").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "resotherm: report: --model is required (or --db for a fleet report)\n");
  r = run_resotherm("report --model '" + f.model.string() + "' --out '" + (dir / "rep").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "resotherm: report: give --chamber, --run or both (with --model)\n");
  EXPECT_FALSE(fs::exists(dir / "rep"));
}

// A frequency far outside the range (a glitch of 1e76 Hz) compensates to
// 1e153: its squares overflowed the deviations, and the noise-parameter
// reading then looped for ever.
TEST(ReportCommand, ACompensatedRateTooLargeForTheStatisticsIsRefusedNamingItsCell) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  std::string run = read_file(f.run);
  const auto [third_row, cell] = line4_freq_cell(run);
  run.replace(cell, run.find(',', cell) - cell, "1e76");
  write_file(f.run, run);
  const auto r = run_resotherm(report_args(f, dir / "rep"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(":4:" + std::to_string(cell - third_row + 1) + ": column 'freq_hz': the compensated rate"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "rep" / "index.html"));
}

TEST(ReportCommand, WithoutGnuplotItFailsClearlyAndWritesNothing) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  const std::string cmd = "env PATH=/nonexistent '" + std::string(RESOTHERM_EXE) + "' report --model '" +
                          f.model.string() + "' --chamber '" + f.chamber.string() + "' --out '" +
                          (dir / "rep2").string() + "' 2>'" + (dir / "err.txt").string() + "'";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  EXPECT_NE(read_file(dir / "err.txt").find("gnuplot is not installed"), std::string::npos) << read_file(dir / "err.txt");
  EXPECT_FALSE(fs::exists(dir / "rep2")) << "a report folder it created is removed again";
}

// A file where the report folder should be was found only after the
// figures, in a filesystem message; now first, in one line, the file kept.
TEST(ReportCommand, AFileGivenAsTheFolderFailsFirstAndStaysAsItWas) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  write_file(dir / "taken", "mine");
  for (const std::string args :
       {"report --model '" + f.model.string() + "' --chamber '" + f.chamber.string() + "' --out",
        "report --db 'sqlite:" + (dir / "line.db").string() + "' --out",
        "calibrate --input '" + f.chamber.string() + "' --out '" + (dir / "m.json").string() + "' --report"}) {
    const auto r = run_resotherm(args + " '" + (dir / "taken").string() + "'");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_NE(r.err.find("taken: cannot write there: not a folder"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(read_file(dir / "taken"), "mine");
  }
  EXPECT_FALSE(fs::exists(dir / "m.json"));
}

TEST(ReportCommand, AnInputInTheFolderUnderTheNameOfAnOutputIsRefusedAndKept) {
  const auto dir = scratch_dir();
  auto f = write_fixture(dir, 100);
  const auto out = dir / "rep";
  fs::create_directories(out);
  f.run = out / "run_raw.dat";  // a name the report writes
  fs::copy_file(dir / "run.csv", f.run);
  const std::string before = read_file(f.run);
  const auto r = run_resotherm(report_args(f, out));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("run_raw.dat: is the input"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(f.run), before);
  EXPECT_FALSE(fs::exists(out / "index.html"));
}

TEST(ReportCommand, UsageErrorsExitWithTwo) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir, 100);
  EXPECT_EQ(run_resotherm("report --model '" + f.model.string() + "' --out x").status, 2);  // neither run nor chamber
  EXPECT_EQ(run_resotherm("report --run r.csv --out x").status, 2);                          // no model
  EXPECT_EQ(run_resotherm("report --model m --run r --out x --tau -1").status, 2);
  const auto help = run_resotherm("report --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Example:"), std::string::npos);
}

TEST(ReportCommand, TheRunFigureGivesTheCompensatedAveragesAnAxisTheyFillAThirdOf) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  const auto out = dir / "rep";
  ASSERT_EQ(run_resotherm(report_args(f, out)).status, 0);
  const std::string gp = read_file(out / "run.gp");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"(set yrange \[([-0-9.e+]+):([-0-9.e+]+)\]  # compensated panel\nplot 'run_comp_avg.dat')")))
      << gp;
  const double lo = std::stod(m[1]), hi = std::stod(m[2]);
  const auto y = dat_column(out / "run_comp_avg.dat", 1);
  ASSERT_GT(y.size(), 100u);
  const auto [min, max] = std::minmax_element(y.begin(), y.end());
  EXPECT_GE((*max - *min) / (hi - lo), 1.0 / 3.0) << "spread " << *max - *min << " on " << lo << "…" << hi;
  EXPECT_TRUE(lo <= *min && *max <= hi);
}

TEST(ReportCommand, EveryLinkResolvesNoKeyCoversALabelAndOnlyPublicSourcesAreCited) {
  const auto dir = scratch_dir();
  const auto f = write_fixture(dir);
  const auto out = dir / "rep";
  ASSERT_EQ(run_resotherm(report_args(f, out)).status, 0);
  const std::string html = read_file(out / "index.html");
  const auto links = hrefs(html);
  // The three inputs (one folder up), and each figure's SVG, script and data.
  EXPECT_GE(links.size(), 3u + 5u * 3u);
  for (const char* want : {"../model.json", "../chamber.csv", "../run.csv", "run.svg", "run.gp", "run_comp_avg.dat"})
    EXPECT_NE(std::find(links.begin(), links.end(), want), links.end()) << want;
  for (const auto& href : links) {
    EXPECT_EQ(href.find(':'), std::string::npos) << "not a relative link: " << href;
    EXPECT_TRUE(fs::is_regular_file(out / href)) << "broken link: " << href;
  }
  // A reader has the paper and the standards, not the project's design notes.
  EXPECT_EQ(html.find("design §"), std::string::npos);
  EXPECT_NE(html.find("GJB 2426A"), std::string::npos);
  EXPECT_NE(html.find("IEEE Std 952"), std::string::npos);
  EXPECT_NE(html.find("NIST SP 1065"), std::string::npos);
  EXPECT_NE(html.find("<dt>report by</dt><dd>resotherm "), std::string::npos);
  for (const char* name : {"thermometer", "bias", "run", "adev", "comparison"}) {
    const std::string svg = read_file(out / (std::string(name) + ".svg"));
    for (const auto& hit : key_label_overlaps(svg)) ADD_FAILURE() << name << ".svg: " << hit;
  }
}
