#include "resotherm/workflow/demo.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <span>

#include "resotherm/io/json_text.hpp"
#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/calib/calibration.hpp"
#include "resotherm/calib/plateau_detection.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/sim/gyro_simulator.hpp"
#include "resotherm/sim/scenario.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/report.hpp"
#include "resotherm/workflow/simulation.hpp"

namespace resotherm::workflow {

namespace {

// The seed paper's numbers (docs/physics.md): eqs. (18)–(19) and §3.3.
struct PaperNumbers {
  double k_hz_per_c = 0.0536;
  double f0_hz = 3837.47;  // eq. (18) prints 3837.4; 3836.9354 Hz at −10 °C implies 3837.47
  double c0 = 1469.5, c1 = -36.92, c2 = -0.25;
  double stability_before_dph = 3.0, stability_after_dph = 1.0;  // "about"
  double reduction = 0.65;                                      // "about 65 %"
};

// One simulated run held in columns.
struct Run {
  sim::Scenario scenario;
  std::uint64_t seed = 0;
  std::vector<double> time_s, chamber_c, case_c, freq_hz, rate_dph, resonator_c, true_bias_dph;
  double tau0_s() const { return 1.0 / scenario.rate_hz; }
};

Run simulate(const std::string& name, std::uint64_t seed, const std::filesystem::path& csv) {
  Run r;
  r.scenario = *sim::find_scenario(name);
  r.seed = seed;
  sim::GyroSimulator simulator(r.scenario, seed);
  io::OutputFile out(csv.string());
  out.write(sim_csv_header());
  sim::SimSample s;
  while (simulator.next(s)) {
    append_sim_row(out.buffer(), s);
    out.flush_if_large();
    r.time_s.push_back(s.time_s);
    r.chamber_c.push_back(s.chamber_temp_c);
    r.case_c.push_back(s.case_temp_c);
    r.freq_hz.push_back(s.freq_hz);
    r.rate_dph.push_back(s.rate_dph);
    r.resonator_c.push_back(s.resonator_temp_c);
    r.true_bias_dph.push_back(s.true_bias_dph);
  }
  out.commit();
  return r;
}

double mean_of(const std::vector<double>& v, std::size_t first, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = first; i < first + n; ++i) s += v[i];
  return s / static_cast<double>(n);
}

// A bias model against a measured temperature (case sensor or the truth),
// fitted over the same plateau tails the sensorless calibration used.
std::vector<double> fit_bias_against(const Run& chamber, const calib::PlateauDetection& plateaus,
                                     const std::vector<double>& temp_c, int order, const char* what) {
  std::vector<double> t, q;
  for (const auto& p : plateaus.holds) {
    if (!p.used) continue;
    t.push_back(mean_of(temp_c, p.first, p.samples));
    q.push_back(mean_of(chamber.rate_dph, p.first, p.samples));
  }
  const fit::FitResult r = fit::fit_polynomial(t, q, order);
  if (!r.ok()) throw io::DataError(fmt::format("demo: bias fit against the {} failed: {}", what, r.message));
  return r.coefficients;
}

double stability(std::span<const double> y, double tau0_s, double tau_s) {
  return analysis::bias_stability(y, tau0_s, {.tau_s = tau_s}).stability;
}

struct Compensated {
  std::vector<double> sensorless, case_sensor, ideal, temp_hat_c;
};

Compensated compensate(const Run& run, const model::GyroModel& model, const std::vector<double>& case_coeffs,
                       const std::vector<double>& ideal_coeffs) {
  core::Compensator<double> sensorless(io::to_core<double>(model.axis()));
  Compensated c;
  for (std::size_t i = 0; i < run.rate_dph.size(); ++i) {
    const auto s = sensorless(run.freq_hz[i], run.rate_dph[i]);  // eq. (17)
    c.sensorless.push_back(s.rate);
    c.temp_hat_c.push_back(s.temp_c);
    c.case_sensor.push_back(run.rate_dph[i] - fit::evaluate_polynomial(case_coeffs, run.case_c[i]));
    c.ideal.push_back(run.rate_dph[i] - fit::evaluate_polynomial(ideal_coeffs, run.resonator_c[i]));
  }
  return c;
}

void write_compensated(const std::filesystem::path& path, const Run& run, const Compensated& c) {
  io::OutputFile out(path.string());
  out.write("time_s,rate_dph,rate_comp,rate_comp_case,rate_comp_ideal,temp_hat_c,case_temp_c,resonator_temp_c,"
            "true_bias_dph\n");
  for (std::size_t i = 0; i < run.rate_dph.size(); ++i) {
    std::string& b = out.buffer();
    for (double v : {run.time_s[i], run.rate_dph[i], c.sensorless[i], c.case_sensor[i], c.ideal[i], c.temp_hat_c[i],
                     run.case_c[i], run.resonator_c[i]}) {
      io::append_number(b, v);
      b.push_back(',');
    }
    io::append_number(b, run.true_bias_dph[i]);
    b.push_back('\n');
    out.flush_if_large();
  }
  out.commit();
}

ThreeWay three_way(const Run& run, const Compensated& c, double tau_s) {
  ThreeWay w;
  w.scenario = run.scenario.name;
  w.uncompensated = stability(run.rate_dph, run.tau0_s(), tau_s);
  w.sensorless = stability(c.sensorless, run.tau0_s(), tau_s);
  w.case_sensor = stability(c.case_sensor, run.tau0_s(), tau_s);
  w.ideal = stability(c.ideal, run.tau0_s(), tau_s);
  return w;
}

std::string pct(double x) { return fmt::format("{:+.2f} %", 100.0 * x); }

// The runs of the static test and the open claim: scenario, file stem.
const std::vector<std::pair<std::string, std::string>>& demo_runs() {
  static const std::vector<std::pair<std::string, std::string>> runs{
      {"paper-static", "static"}, {"ambient-swing", "ambient_swing"}, {"power-on", "power_on"}};
  return runs;
}

// What the demo found: the calibration, the two other thermometers' bias
// models and each run compensated three ways (the static test first).
struct DemoOutcome {
  CalibrateRun calibrated;
  calib::Calibration auto_cal;  // the order the data would choose by itself (docs/physics.md, the method)
  std::vector<double> case_coeffs, ideal_coeffs;
  std::vector<ThreeWay> comparisons;
  const ThreeWay& static_result() const { return comparisons.front(); }
  double reduction() const { return 1.0 - static_result().sensorless / static_result().uncompensated; }
};

// 1. The paper's chamber test, §3.1–3.2, calibrated as `resotherm calibrate`
// does, and model.json; 2. the 6 h static test, §3.3, and the runs that test
// the open claim, with their CSVs.
DemoOutcome simulate_and_calibrate(const DemoArgs& args, const std::filesystem::path& dir) {
  DemoOutcome o;
  const Run chamber = simulate("paper-chamber", args.seed, dir / "chamber.csv");
  CalibrateArgs calibrate_args;
  calibrate_args.input = (dir / "chamber.csv").string();
  calibrate_args.bias_order = args.bias_order;
  o.calibrated = run_calibration(calibrate_args);
  const calib::PlateauDetection& plateaus = o.calibrated.plateaus;
  o.auto_cal = calib::calibrate(o.calibrated.points, {.bias_order = 0});
  model::GyroModel& model = o.calibrated.model;
  model.provenance.made_by = "resotherm demo";
  io::write_model((dir / "model.json").string(), model);

  // The two other thermometers, fitted over the same plateau tails.
  o.case_coeffs = fit_bias_against(chamber, plateaus, chamber.case_c, args.bias_order, "case sensor");
  o.ideal_coeffs = fit_bias_against(chamber, plateaus, chamber.resonator_c, args.bias_order, "resonator temperature");

  const auto& runs = demo_runs();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run run = simulate(runs[i].first, args.seed + 1 + i, dir / (runs[i].second + ".csv"));
    const Compensated c = compensate(run, model, o.case_coeffs, o.ideal_coeffs);
    write_compensated(dir / (runs[i].second + "_comp.csv"), run, c);
    o.comparisons.push_back(three_way(run, c, args.tau_s));
  }
  return o;
}

// 3. summary.json.
nlohmann::json summary_json(const DemoArgs& args, const DemoOutcome& o) {
  const PaperNumbers paper;
  const calib::Calibration& cal = o.calibrated.calibration;
  const calib::Calibration& auto_cal = o.auto_cal;
  const ThreeWay& static_result = o.static_result();
  const auto& runs = demo_runs();
  nlohmann::json s;
  s["format"] = "resotherm-demo-summary";
  s["version"] = 1;
  s["seed"] = args.seed;
  s["tau_s"] = args.tau_s;
  s["units"] = {{"rate", "°/h"}, {"frequency", "Hz"}, {"temperature", "°C"}, {"time", "s"}};
  s["thermometer"] = {{"k_hz_per_c", cal.thermometer.k_hz_per_c},
                      {"f0_hz", cal.thermometer.f0_hz},
                      {"k_std_error_hz_per_c", cal.thermometer.k_std_error},
                      {"f0_std_error_hz", cal.thermometer.f0_std_error},
                      {"max_residual_hz", cal.thermometer.max_residual_hz},
                      {"nonlinearity", cal.thermometer.nonlinearity}};
  s["bias"] = {{"coefficients", cal.bias.coefficients},
               {"std_errors", cal.bias.std_errors},
               {"order", cal.bias.order},
               {"max_residual_dph", cal.bias.max_residual},
               {"against", "T_hat = (f - f0_hz) / k_hz_per_c"},
               {"order_chosen_from_data", auto_cal.ok() ? auto_cal.bias.order : 0},
               {"order_criterion", auto_cal.ok() ? auto_cal.bias.criterion : auto_cal.message}};
  s["stability_before"] = static_result.uncompensated;
  s["stability_after"] = static_result.sensorless;
  s["reduction"] = o.reduction();
  s["stability_definition"] = "1 sigma (n-1) of non-overlapping tau_s averages of the 6 h static test (GJB)";
  nlohmann::json used = nlohmann::json::array();
  for (const auto& p : o.calibrated.plateaus.holds)
    used.push_back({{"used", p.used},
                    {"chamber_temp_c", p.chamber_temp_c},
                    {"tail_start_s", p.start_s},
                    {"tail_end_s", p.end_s},
                    {"freq_hz", p.freq_hz},
                    {"rate_dph", p.rate},
                    {"note", p.note}});
  s["plateaus"] = used;
  nlohmann::json cmp = nlohmann::json::object();
  for (const auto& w : o.comparisons)
    cmp[w.scenario] = {{"uncompensated", w.uncompensated},
                       {"sensorless", w.sensorless},
                       {"case_sensor", w.case_sensor},
                       {"ideal", w.ideal},
                       {"case_over_sensorless", w.case_sensor / w.sensorless},
                       {"sensorless_over_ideal", w.sensorless / w.ideal}};
  s["thermometer_comparison"] = cmp;
  s["thermometer_comparison_models"] = {{"sensorless", cal.bias.coefficients},
                                        {"case_sensor", o.case_coeffs},
                                        {"ideal", o.ideal_coeffs},
                                        {"note", "bias polynomials, ascending powers of the temperature each uses, "
                                                 "fitted over the same plateau tails"}};
  s["paper"] = {{"k_hz_per_c", paper.k_hz_per_c},
                {"f0_hz", paper.f0_hz},
                {"bias_coefficients", {paper.c0, paper.c1, paper.c2}},
                {"stability_before", paper.stability_before_dph},
                {"stability_after", paper.stability_after_dph},
                {"reduction", paper.reduction},
                {"source", "Zheng et al. 2017, eqs. (18)-(19), section 3.3"}};
  nlohmann::json files = {{"model", "model.json"}, {"chamber", "chamber.csv"}};
  for (const auto& r : runs) {
    files[r.first] = r.second + ".csv";
    files[r.first + "_compensated"] = r.second + "_comp.csv";
  }
  s["files"] = files;
  nlohmann::json scen = nlohmann::json::array();
  for (std::size_t i = 0; i <= runs.size(); ++i)
    scen.push_back({{"name", i == 0 ? "paper-chamber" : runs[i - 1].first}, {"seed", args.seed + i}});
  s["scenarios"] = scen;
  return s;
}

// 3b. DIR/index.html, the report of the paper's static test; the model
// given with the plateau points it was fitted to.
void write_demo_report(const DemoArgs& args, const std::filesystem::path& dir, const DemoOutcome& o) {
  ReportRequest report;
  report.model = o.calibrated.model;
  report.model_path = (dir / "model.json").string();
  report.chamber_path = (dir / "chamber.csv").string();
  report.run_path = (dir / "static.csv").string();
  report.case_bias_coefficients = o.case_coeffs;
  report.ideal_bias_coefficients = o.ideal_coeffs;
  report.tau_s = args.tau_s;
  report.title = "resotherm demo: the seed paper's experiment on the simulator";
  report.commands = {fmt::format("resotherm demo --out {} --seed {} --tau {} --bias-order {}", args.out_dir, args.seed,
                                 io::format_number(args.tau_s), args.bias_order)};
  write_report(report, dir);
}

// 4. The table: the paper's numbers beside resotherm's, then the open claim.
std::string demo_table(const DemoArgs& args, const DemoOutcome& o) {
  const PaperNumbers paper;
  const calib::Calibration& cal = o.calibrated.calibration;
  const calib::Calibration& auto_cal = o.auto_cal;
  const calib::PlateauDetection& plateaus = o.calibrated.plateaus;
  const ThreeWay& static_result = o.static_result();
  const auto& c = cal.bias.coefficients;
  std::string t;
  auto row = [&t](const std::string& what, const std::string& unit, double p, double r, int prec) {
    t += fmt::format("  {:<27} {:<9} {:>12.{}f} {:>12.{}f} {:>+12.{}f} {:>9}\n", what, unit, p, prec, r, prec, r - p,
                     prec, pct(r / p - 1.0));
  };
  t += fmt::format("resotherm demo: the seed paper's experiment on the simulator (seed {}, tau = {} s)\n\n",
                   args.seed, io::format_number(args.tau_s));
  t += fmt::format("  {:<27} {:<9} {:>12} {:>12} {:>12} {:>9}\n", "quantity", "unit", "paper", "resotherm",
                   "difference", "relative");
  row("thermometer k", "Hz/°C", paper.k_hz_per_c, cal.thermometer.k_hz_per_c, 5);
  row("thermometer f0 (0 °C)", "Hz", paper.f0_hz, cal.thermometer.f0_hz, 4);
  row("bias c0", "°/h", paper.c0, c.size() > 0 ? c[0] : 0.0, 2);
  row("bias c1", "°/h/°C", paper.c1, c.size() > 1 ? c[1] : 0.0, 3);
  row("bias c2", "°/h/°C²", paper.c2, c.size() > 2 ? c[2] : 0.0, 4);
  row("drift before (6 h static)", "°/h", paper.stability_before_dph, static_result.uncompensated, 3);
  row("drift after", "°/h", paper.stability_after_dph, static_result.sensorless, 3);
  t += fmt::format("  {:<27} {:<9} {:>12} {:>12}\n", "reduction", "", "about 65 %",
                   fmt::format("{:.1f} %", 100.0 * o.reduction()));
  t += fmt::format("\n  plateaus used: {} of {}\n", plateaus.used_count(), plateaus.holds.size());
  t += fmt::format("  thermometer max residual: {:.4f} Hz (paper: 0.01 Hz)\n", cal.thermometer.max_residual_hz);
  t += fmt::format("  bias fit max residual: {:.3f} °/h (paper: < 1 °/h)\n", cal.bias.max_residual);
  t += fmt::format("  bias order: {} (the paper's); chosen from the data: {}\n    ({})\n", cal.bias.order,
                   auto_cal.ok() ? std::to_string(auto_cal.bias.order) : std::string("none"),
                   auto_cal.ok() ? auto_cal.bias.criterion : auto_cal.message);
  t += "\nThe open claim: which thermometer? Drift (1σ of " + io::format_number(args.tau_s) +
       " s averages, °/h) of one run compensated three ways\n\n";
  t += fmt::format("  {:<15} {:>14} {:>12} {:>12} {:>12} {:>10} {:>10}\n", "scenario", "uncompensated",
                   "sensorless", "case sensor", "ideal", "case/sens", "sens/ideal");
  for (const auto& w : o.comparisons)
    t += fmt::format("  {:<15} {:>14.3f} {:>12.3f} {:>12.3f} {:>12.3f} {:>10.1f} {:>10.3f}\n", w.scenario,
                     w.uncompensated, w.sensorless, w.case_sensor, w.ideal, w.case_sensor / w.sensorless,
                     w.sensorless / w.ideal);
  t += "\n  sensorless: T̂ = (f − f0)/k from the resonance frequency (eq. 17); case sensor: a sensor on the case;\n"
       "  ideal: the true resonator temperature. Each bias model is fitted over the same plateau tails.\n";
  t += fmt::format("\nWrote {}/summary.json, model.json, the CSVs (chamber, static, ambient_swing, power_on, *_comp) "
                   "and the report index.html.\n",
                   args.out_dir);
  return t;
}

}  // namespace

DemoResult run_demo(const DemoArgs& args) {
  namespace fs = std::filesystem;
  const fs::path dir(args.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::DataError(fmt::format("{}: cannot create the output folder: {}", args.out_dir, ec.message()));
  const DemoOutcome outcome = simulate_and_calibrate(args, dir);
  const std::string summary = io::json_text(summary_json(args, outcome)) + "\n";
  io::write_text_file((dir / "summary.json").string(), summary);
  write_demo_report(args, dir, outcome);
  return {summary, demo_table(args, outcome)};
}

}  // namespace resotherm::workflow
