#pragma once
// The page of one unit, what `report`, `calibrate --report` and `demo`
// show: the model and its fit quality, per axis the thermometer and bias
// fits over the chamber log, a run before and after compensation with its
// bias stability, Allan deviation and noise parameters, the compensations
// by temperature source side by side, and verdicts against limits. Built
// from typed results: workflow reads the files and runs the analyses; this
// composes the text, tables and figures (render_figures() draws them,
// write_html_report() writes the page).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/model/gyro_model.hpp"
#include "resotherm/report/decimation.hpp"
#include "resotherm/report/figures.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/report/html_report.hpp"
#include "resotherm/report/limits.hpp"
#include "resotherm/report/noise_tables.hpp"

namespace resotherm::report {

// The chamber log of one axis, reduced for the figures.
struct ChamberCurves {
  std::size_t rows = 0;
  // Frequency against the chamber temperature, thinned (none for a sensor
  // model); through_lags: the temperature went through the model's two
  // identified thermal lags, as a ramp's thermometer was fitted.
  Series thermometer;
  bool through_lags = false;
  // Bias against the model's x (T̂, the sensor temperature, f − f_ref),
  // τ-averaged and thinned; for a ramp model per point > 0 heating, < 0
  // cooling, 0 soak (else empty).
  Series bias;
  std::vector<double> direction;
};

// What gave the ideal compensation of a simulated run.
enum class IdealSource { true_temperature_polynomial, true_bias, model_at_true_temperature };

// A compensation of the run by another temperature source.
struct Compensation {
  analysis::BiasStability stability;
  Series averages;  // τ-averages over time
};

// One statistic of the stability figure, before and after compensation.
struct StatisticCurves {
  analysis::Statistic statistic = analysis::Statistic::oadev;
  AllanCurve before, after;
};

struct RunPage {
  std::string path;
  std::size_t samples = 0;
  double tau0_s = 0.0;
  double tau_s = 0.0;                 // of the averages, m·τ0
  unsigned long long out_of_range = 0;  // samples outside the calibrated range
  Envelope raw, compensated;          // min/max per bucket
  Series raw_averages, compensated_averages;
  Series temp_hat;                    // τ-averages of T̂ (a sensor model's temperature)
  std::optional<Series> case_temp, true_temp;
  analysis::BiasStability before, after;
  std::optional<Compensation> case_sensor;  // by the case sensor
  std::optional<Compensation> ideal;        // by the truth of a simulated run
  IdealSource ideal_source = IdealSource::model_at_true_temperature;
  bool case_polynomial_fitted = false;      // the case sensor drives a polynomial of its own
  bool deg_per_hour = false;                // noise terms in °, °/√h, ...
  AllanCurve allan_before, allan_after;     // oadev, octave τ
  std::vector<StatisticCurves> statistics;  // the figure's, in request order
  NoiseFitInput noise_fit;
};

struct UnitPageInput {
  std::string title;
  std::string generator;              // "resotherm 0.1.0"
  std::vector<std::string> commands;  // that reproduce the report
  model::GyroModel model;
  std::string rate_unit;
  double tau_s = 10.0;                // requested τ of the averages, s
  std::vector<std::optional<ChamberCurves>> chambers;  // per model axis (empty: none for any)
  std::optional<RunPage> run;
  std::string model_path, chamber_path, run_path;  // as given ("": none; model: from calibrate)
  std::vector<FileLink> files;
  std::string limits_path;
  std::vector<Verdict> verdicts;      // one per limit, in file order
};

struct UnitPage {
  HtmlReport html;
  std::vector<Figure> figures;  // each drawn wide and narrow
};

UnitPage unit_page(const UnitPageInput& in);

}  // namespace resotherm::report
