// resotherm noise: gyro noise parameters for navigation filters, with intervals.
#include <fmt/core.h>

#include <filesystem>

#include "choice_option.hpp"
#include "command.hpp"
#include "finite_option.hpp"
#include "rate_options.hpp"
#include "ulog_option.hpp"

#include "resotherm/io/output_file.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/filter_noise_file.hpp"
#include "resotherm/workflow/noise_analysis.hpp"

namespace resotherm::app {
namespace {

enum class NoiseFormat { text, json, kalibr, openvins, vins, orbslam3, px4, ardupilot };

}  // namespace

void add_noise_command(CLI::App& app, Runner& run) {
  struct NoiseArgs {
    workflow::NoiseRequest request;
    NoiseFormat format = NoiseFormat::text;
    std::string out;
    std::string figure_dir;
  };
  auto args = std::make_shared<NoiseArgs>();
  auto* sub = app.add_subcommand(
      "noise",
      "Gyro noise parameters for navigation filters: per axis the white-noise density N (angle random walk),\n"
      "bias instability B with the curve's minimum sigma_min at tau_min, rate random walk K, quantisation Q and\n"
      "rate ramp R where they show, each with a 95 % interval and the tau range that supports it, in the\n"
      "column's unit, in SI (rad/s/sqrt(Hz), rad/s, rad/s^2/sqrt(Hz)) and in deg/sqrt(h), deg/h. The estimator\n"
      "fits the IEEE Std 952 noise model to the whole overlapping Allan variance curve (generalised least\n"
      "squares with the estimates' covariance, non-negative terms: AVLR, Jurado et al., NAVIGATION 2019); the\n"
      "IEEE 952 slope-line readings are shown beside it, with warnings where they disagree beyond their\n"
      "intervals or a term rests on fewer than 3 tau points. --format writes the file a filter reads.");
  add_rate_source_options(*sub, args->request.source);
  sub->get_option("--col")->description("the gyro columns, one axis each: gx_dps,gy_dps,gz_dps");
  add_topic_option(*sub, args->request.source.topic);
  sub->add_option("--confidence", args->request.confidence, "confidence of the intervals")
      ->capture_default_str()
      ->check(open_unit_interval);
  add_choice_option(*sub, "--format", args->format,
                    Choices<NoiseFormat>{{"text", NoiseFormat::text},
                                         {"json", NoiseFormat::json},
                                         {"kalibr", NoiseFormat::kalibr},
                                         {"openvins", NoiseFormat::openvins},
                                         {"vins", NoiseFormat::vins},
                                         {"orbslam3", NoiseFormat::orbslam3},
                                         {"px4", NoiseFormat::px4},
                                         {"ardupilot", NoiseFormat::ardupilot}},
                    "text (the table), json, or a filter's file: kalibr (imu.yaml), openvins (kalibr_imu_chain.yaml), "
                    "vins (VINS-Fusion), orbslam3, px4 (EKF2 parameter file), ardupilot (EKF3 .param); each file's "
                    "comments give the conversion");
  sub->add_option("--out", args->out, "write to this file (atomically) instead of stdout");
  sub->add_option("--figure", args->figure_dir,
                  "also draw the curves and the fitted models into this folder (created): adev.svg, and the Welch "
                  "spectra with each axis's N as psd.svg, with their gnuplot scripts and data (needs gnuplot)");
  sub->footer(
      "Units: from --unit or the column name's suffix (gx_dps: deg/s); the filter formats need one.\n"
      "Examples:\n"
      "  resotherm noise --input imu.csv --col gx_dps,gy_dps,gz_dps --rate-hz 100\n"
      "  resotherm noise --input imu.csv --col gx_dps,gy_dps,gz_dps --time-col time_s --format kalibr --out imu.yaml\n"
      "  resotherm noise --input imu.csv --col wx,wy,wz --unit radps --rate-hz 200 --format px4 --out ekf2.params\n"
      "  resotherm noise --input flight.ulg --topic sensor_gyro --col x,y,z --format kalibr --out imu.yaml");
  on_run(sub, run, [args] {
    auto& a = *args;
    a.request.columns = workflow::column_names(a.request.source.column, "--col");
    workflow::refuse_repeated_names(a.request.columns, "--col");
    if (!a.out.empty()) io::check_output_not_input(a.out, {a.request.source.input});
    const auto analysis = workflow::analyse_noise(a.request);
    std::string text;
    switch (a.format) {
      case NoiseFormat::text: text = workflow::noise_text(analysis); break;
      case NoiseFormat::json: text = workflow::noise_json(analysis); break;
      case NoiseFormat::kalibr: text = filter_noise_file(analysis, workflow::FilterFormat::kalibr); break;
      case NoiseFormat::openvins: text = filter_noise_file(analysis, workflow::FilterFormat::openvins); break;
      case NoiseFormat::vins: text = filter_noise_file(analysis, workflow::FilterFormat::vins); break;
      case NoiseFormat::orbslam3: text = filter_noise_file(analysis, workflow::FilterFormat::orbslam3); break;
      case NoiseFormat::px4: text = filter_noise_file(analysis, workflow::FilterFormat::px4); break;
      case NoiseFormat::ardupilot: text = filter_noise_file(analysis, workflow::FilterFormat::ardupilot); break;
    }
    // The warnings on stderr when the output is a filter's file (its comments hold the figures, not them).
    if (a.format != NoiseFormat::text)
      for (const auto& axis : analysis.axes)
        for (const auto& w : axis.warnings)
          fmt::print(stderr, "resotherm noise: {}: {}\n", text::terminal(axis.column), text::terminal(w));
    if (!a.figure_dir.empty()) {
      std::filesystem::create_directories(a.figure_dir);
      report::render_figures({workflow::noise_figure(analysis), workflow::noise_psd_figure(analysis)}, a.figure_dir);
    }
    if (a.out.empty())
      fmt::print("{}", text);
    else
      io::write_text_file(a.out, text);
    return exit_ok;
  });
}

}  // namespace resotherm::app
