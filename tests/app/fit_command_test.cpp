// `resotherm fit` (docs/cli-contract.md): its JSON keys, its table, and its refusals.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using resotherm::test::run_resotherm;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

// x = 1..4, y = 1,3,2,4: intercept 0.5, slope 0.8, R² 0.64 (least_squares_test).
constexpr const char* line_csv = "# a comment line\nx,y,z\n1,1,5\n2,3,5\n3,2,5\n4,4,5\n";

TEST(FitCommand, JsonHasTheContractKeys) {
  const auto p = scratch_dir() / "line.csv";
  write_file(p, line_csv);
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x x --y y --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("coefficients").size(), 2u);
  EXPECT_NEAR(j["coefficients"][0].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(j["coefficients"][1].get<double>(), 0.8, 1e-15);
  EXPECT_NEAR(j.at("std_errors")[1].get<double>(), std::sqrt(0.18), 1e-15);
  EXPECT_NEAR(j.at("residual_sd").get<double>(), std::sqrt(0.9), 1e-15);
  EXPECT_NEAR(j.at("r_squared").get<double>(), 0.64, 1e-15);
  EXPECT_EQ(j.at("n_points"), 4);
  EXPECT_EQ(j.at("rank"), 2);
  EXPECT_EQ(j.at("dof"), 2);
  EXPECT_EQ(j.at("terms"), nlohmann::json({"1", "x"}));
}

TEST(FitCommand, ReadableTableByDefault) {
  const auto p = scratch_dir() / "line.csv";
  write_file(p, line_csv);
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x x --y y --order 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("polynomial of order 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x^2"), std::string::npos);
  EXPECT_NE(r.out.find("residual SD"), std::string::npos);
  EXPECT_NE(r.out.find("R²"), std::string::npos);
}

TEST(FitCommand, NoInterceptAndSeveralX) {
  const auto p = scratch_dir() / "in.csv";
  write_file(p, "a,b,y\n1,0,2\n0,1,3\n1,1,5\n2,1,7\n");  // y = 2a + 3b exactly
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x a,b --y y --no-intercept --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("coefficients").size(), 2u);
  EXPECT_NEAR(j["coefficients"][0].get<double>(), 2.0, 1e-14);
  EXPECT_NEAR(j["coefficients"][1].get<double>(), 3.0, 1e-14);
  EXPECT_EQ(j.at("model"), "linear");
  EXPECT_EQ(j.at("intercept"), false);
  // The same columns given one by one, or with blanks as in a header.
  for (const char* x : {"--x a --x b", "--x 'a, b'"})
    EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' " + x + " --y y --no-intercept --json").out, r.out) << x;
}

TEST(FitCommand, RankDeficiencyIsExitOneWithAClearMessage) {
  const auto p = scratch_dir() / "line.csv";
  write_file(p, line_csv);
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x x,z --y y");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  // z is constant: it duplicates the intercept.
  EXPECT_NE(r.err.find("rank deficient (rank 2 of 3 coefficients)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
  const auto cubic = run_resotherm("fit --input '" + p.string() + "' --x x --y y --order 4");
  EXPECT_EQ(cubic.status, 1);
  EXPECT_NE(cubic.err.find("4 points cannot determine 5 coefficients"), std::string::npos) << cubic.err;
}

TEST(FitCommand, BadCellNamesFileLineAndColumn) {
  const auto p = scratch_dir() / "bad.csv";
  write_file(p, "x,y\n1,2\n2,oops\n3,4\n");
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x x --y y");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(p.string() + ":3:3: column 'y'"), std::string::npos) << r.err;  // column = character position
  const auto missing = run_resotherm("fit --input '" + p.string() + "' --x t --y y");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("'t'"), std::string::npos) << missing.err;
}

TEST(FitCommand, ValuesWhoseSquaresOverflowAreRefusedNotFittedToNaN) {
  const auto p = scratch_dir() / "big.csv";
  write_file(p, "x,y\n1,1\n2,-1e300\n3,1.5e308\n");
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x x --y y");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(p.string() + ":3:3: column 'y': -1e+300 is too large"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(FitCommand, BadUsageIsExitTwo) {
  const auto p = scratch_dir() / "line.csv";
  write_file(p, line_csv);
  EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' --x x,z --y y --order 2").status, 2);
  EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' --x x --y x").status, 2);
  EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' --x x --y y --order 0 --no-intercept").status, 2);
  EXPECT_EQ(run_resotherm("fit --x x --y y").status, 2);
  // An empty name was dropped, a repeated one fitted to "rank deficient".
  for (const char* x : {"x,", ",x", "x,,x", "x,x"}) {
    const auto r = run_resotherm("fit --input '" + p.string() + "' --x '" + x + "' --y y");
    EXPECT_EQ(r.status, 2) << x << ": " << r.err;
    EXPECT_EQ(r.err.rfind("resotherm: --x: ", 0), 0u) << r.err;
  }
  const auto help = run_resotherm("fit --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Example:"), std::string::npos);
}

}  // namespace

namespace {

// --order auto: an exact quadratic on 7 points is called quadratic.
TEST(FitCommand, OrderAutoSelectsAndReportsTheScores) {
  const auto p = scratch_dir() / "quad.csv";
  std::string text = "t,q\n";
  for (int i = 0; i < 7; ++i) {
    const double t = -40.0 + 20.0 * i;
    text += std::to_string(t) + "," + std::to_string(2.0 + 0.0125 * t + 0.00025 * t * t) + "\n";
  }
  write_file(p, text);
  const auto r = run_resotherm("fit --input '" + p.string() + "' --x t --y q --order auto --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("order"), 2);
  ASSERT_EQ(j.at("coefficients").size(), 3u);
  EXPECT_NEAR(j["coefficients"][2].get<double>(), 0.00025, 1e-12);
  ASSERT_EQ(j.at("order_selection").at("scores").size(), 4u);  // orders 1..4 (7 points)
  EXPECT_NE(j["order_selection"]["criterion"].get<std::string>().find("F-test"), std::string::npos);
  const auto table = run_resotherm("fit --input '" + p.string() + "' --x t --y q --order auto");
  EXPECT_NE(table.out.find("<- chosen"), std::string::npos) << table.out;
  EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' --x t --y q --order two").status, 2);
  EXPECT_EQ(run_resotherm("fit --input '" + p.string() + "' --x t --y q --order auto --no-intercept").status, 2);
}

}  // namespace
