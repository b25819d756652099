// `resotherm adev --dynamic --window S`: sigma(tau, t) of sliding windows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "support/cli.hpp"

namespace resotherm::test {
namespace {

// 400 s at 100 Hz of white noise whose σ doubles at t = 200 s.
std::string louder_later(const std::filesystem::path& dir) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  std::string text = "time_s,rate_dph\n";
  char buf[64];
  for (int i = 0; i < 40000; ++i) {
    std::snprintf(buf, sizeof buf, "%.2f,%.17g\n", i * 0.01, (i < 20000 ? 1.0 : 2.0) * g(rng));
    text += buf;
  }
  write_file(dir / "rate.csv", text);
  return (dir / "rate.csv").string();
}

TEST(AdevDynamicCli, WindowsFollowTheChangeOfNoise) {
  const auto csv = louder_later(scratch_dir());
  const auto r = run_resotherm("adev --input " + q(csv) + " --col rate_dph --dynamic --window 40 --step 20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["window_samples"], 4000);
  EXPECT_EQ(j["step_samples"], 2000);
  ASSERT_EQ(j["t_centre_s"].size(), 19u);
  EXPECT_DOUBLE_EQ(j["t_centre_s"][0].get<double>(), 20.0);
  EXPECT_EQ(j["m"].back(), 512);
  ASSERT_EQ(j["deviation"].size(), 19u);
  EXPECT_EQ(j["deviation"][0].size(), j["tau_s"].size());
  EXPECT_NEAR(j["deviation"][0][0].get<double>(), 1.0, 0.05);
  EXPECT_NEAR(j["deviation"][18][0].get<double>(), 2.0, 0.1);
  EXPECT_EQ(j["units"]["deviation"], "dph");
  // The first window is the plain adev of the first 40 s.
  std::string head = "time_s,rate_dph\n";
  const std::string all = read_file(csv);
  std::size_t pos = all.find('\n') + 1;
  for (int i = 0; i < 4000; ++i) {
    const std::size_t end = all.find('\n', pos) + 1;
    head += all.substr(pos, end - pos);
    pos = end;
  }
  write_file(std::filesystem::path(csv).parent_path() / "head.csv", head);
  const auto one = run_resotherm("adev --input " + q(std::filesystem::path(csv).parent_path() / "head.csv") +
                                 " --col rate_dph --json");
  ASSERT_EQ(one.status, 0) << one.err;
  const auto oj = nlohmann::json::parse(one.out);
  ASSERT_EQ(oj["adev"].size(), j["deviation"][0].size());
  for (std::size_t i = 0; i < oj["adev"].size(); ++i)
    EXPECT_NEAR(oj["adev"][i].get<double>() / j["deviation"][0][i].get<double>(), 1.0, 1e-12) << i;
  const auto text = run_resotherm("adev --input " + q(csv) + " --col rate_dph --dynamic --window 100");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("t_centre_s"), std::string::npos);
  EXPECT_NE(text.out.find("every 5000 samples"), std::string::npos) << text.out;  // step: half the window
}

TEST(AdevDynamicCli, FigureIsAHeatMapOfTheWindows) {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not found: no figure to draw";
  const auto dir = scratch_dir();
  const auto csv = louder_later(dir);
  const auto r = run_resotherm("adev --input " + q(csv) + " --col rate_dph --dynamic --window 40 --step 20 --json "
                               "--figure " + q(dir / "fig"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // stdout still the document
  const std::size_t windows = j["t_centre_s"].size(), taus = j["tau_s"].size();
  ASSERT_EQ(windows, 19u);
  // The cells, τ fastest within each window, t in minutes (a 6 min record), on log10 τ: the data the JSON holds.
  std::istringstream in(read_file(dir / "fig" / "dynamic_adev_cells.dat"));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::vector<double> v(3);
    row >> v[0] >> v[1] >> v[2];
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), windows * taus);
  for (std::size_t w = 0; w < windows; ++w)
    for (std::size_t k = 0; k < taus; ++k) {
      const auto& v = rows[w * taus + k];
      EXPECT_NEAR(v[0] * 60.0, j["t_centre_s"][w].get<double>(), 1e-9);
      EXPECT_NEAR(v[1], std::log10(j["tau_s"][k].get<double>()), 1e-12);
      EXPECT_DOUBLE_EQ(v[2], j["deviation"][w][k].get<double>());
    }
  const std::string svg = read_file(dir / "fig" / "dynamic_adev.svg");
  // gnuplot embeds a regular grid as a PNG of one pixel per cell: its IHDR
  // (bytes 16..23: width, height, big-endian) is windows × τ.
  const std::string mark = "xlink:href='data:image/png;base64,";
  const std::size_t at = svg.find(mark);
  ASSERT_NE(at, std::string::npos) << "no image in the plot";
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> png;
  unsigned bits = 0;
  int nbits = 0;
  for (std::size_t i = at + mark.size(); png.size() < 24; ++i) {
    const std::size_t v = alphabet.find(svg.at(i));
    ASSERT_NE(v, std::string::npos);
    bits = (bits << 6) | static_cast<unsigned>(v);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      png.push_back(static_cast<unsigned char>((bits >> nbits) & 0xFF));
    }
  }
  const auto be32 = [&](std::size_t o) {
    return (std::size_t{png[o]} << 24) | (std::size_t{png[o + 1]} << 16) | (std::size_t{png[o + 2]} << 8) | png[o + 3];
  };
  EXPECT_EQ(std::string(png.begin() + 12, png.begin() + 16), "IHDR");
  EXPECT_EQ(be32(16), windows);
  EXPECT_EQ(be32(20), taus);
  for (const char* s : {"Dynamic overlapping Allan deviation of rate_dph", "σ(τ, t) (dph)", "Window centre t (min)",
                        "Averaging time τ (s)", ">0.1</tspan>", ">1</tspan>"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
}

TEST(AdevDynamicCli, Errors) {
  const auto dir = scratch_dir();
  const auto csv = louder_later(dir);
  const std::string base = "adev --input " + q(csv) + " --col rate_dph ";
  EXPECT_EQ(run_resotherm(base + "--dynamic").status, 2);                 // no window
  EXPECT_EQ(run_resotherm(base + "--window 10").status, 2);               // window without --dynamic
  EXPECT_EQ(run_resotherm(base + "--figure " + q(dir / "fig")).status, 2);  // figure without --dynamic
  EXPECT_EQ(run_resotherm(base + "--dynamic --window 10 --stat mtie").status, 2);
  EXPECT_EQ(run_resotherm("adev --input " + q(csv) + " --col rate_dph,time_s --rate-hz 100 --dynamic --window 10").status, 2);
  const auto too_long = run_resotherm(base + "--dynamic --window 1000");
  EXPECT_EQ(too_long.status, 1);
  EXPECT_NE(too_long.err.find("--window"), std::string::npos) << too_long.err;
}

}  // namespace
}  // namespace resotherm::test
