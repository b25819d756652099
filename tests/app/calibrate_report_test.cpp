// `calibrate --report DIR`: the calibration's own report, with the plateau
// points the calibration used, from the simulator's paper-chamber log.
#include <gtest/gtest.h>

#include <sstream>

#include "support/cli.hpp"

using namespace resotherm::test;
namespace fs = std::filesystem;

TEST(CalibrateReport, WritesTheThermometerAndBiasFiguresWithThePlateausUsed) {
  const auto dir = scratch_dir();
  const auto chamber = dir / "chamber.csv";
  ASSERT_EQ(run_resotherm("simulate --scenario paper-chamber --seed 1 --out '" + chamber.string() + "'").status, 0);
  const auto r = run_resotherm("calibrate --input '" + chamber.string() + "' --out '" + (dir / "model.json").string() +
                               "' --report '" + (dir / "rep").string() + "' --unit-id SN-0042");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Report written to"), std::string::npos) << r.out;
  const std::string html = read_file(dir / "rep" / "index.html");
  for (const char* name : {"thermometer.svg", "bias.svg"}) EXPECT_TRUE(fs::exists(dir / "rep" / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "rep" / "adev.svg")) << "no run, no Allan deviation";
  // The paper's chamber has 7 plateaus (−10…50 °C every 10 °C): one data row each.
  std::istringstream plateaus(read_file(dir / "rep" / "thermometer_plateaus.dat"));
  std::string line;
  std::size_t rows = 0;
  while (std::getline(plateaus, line))
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 7u);
  EXPECT_NE(html.find("7 soaked plateaus"), std::string::npos);
  EXPECT_NE(html.find("Fit quality"), std::string::npos);
  // The reproducing command is the one typed, every option in it.
  EXPECT_NE(html.find("resotherm calibrate --input"), std::string::npos);
  EXPECT_NE(html.find("--unit-id SN-0042"), std::string::npos);
  // The header: the model's provenance, and links to the model and the log beside the report.
  EXPECT_NE(html.find("<dt>unit</dt><dd>SN-0042</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>calibrated</dt><dd>20"), std::string::npos);
  EXPECT_NE(html.find("<dt>calibrated by</dt><dd>resotherm "), std::string::npos);
  EXPECT_NE(html.find("<dt>calibration input</dt>"), std::string::npos);
  EXPECT_NE(html.find("<dt>model</dt><dd><a href=\"../model.json\">"), std::string::npos);
  EXPECT_NE(html.find("<dt>chamber log</dt><dd><a href=\"../chamber.csv\">"), std::string::npos);
}
