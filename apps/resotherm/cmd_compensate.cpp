// resotherm compensate: eq. (17) sample by sample, streaming with bounded
// memory: every input line is passed through byte for byte, the compensated
// rate appended in shortest round-trip form (design §5).
#include <fmt/core.h>

#include <cmath>
#include <memory>

#include "command.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::app {

namespace {

struct CompensateArgs {
  std::string model;
  std::string input;
  std::string out;
  std::string freq_col = "freq_hz";
  std::string rate_col = "rate_dph";
  std::string out_col = "rate_comp";
  std::string time_col = "time_s";  // checked to increase when the input has it
  std::string delimiter;            // of the input: "" detected, or , ; tab
};

int run_compensate(const CompensateArgs& a) {
  if (const char* why = io::column_name_problem(a.out_col)) throw UsageError("--out-col: " + std::string(why));
  io::check_output_not_input(a.out, {a.model, a.input});
  const io::ModelDocument doc = io::read_model(a.model);
  core::Compensator<double> compensate(io::to_core<double>(doc));
  io::CsvReader reader(a.input, {.delimiter = io::delimiter_option(a.delimiter)});
  const std::size_t freq = reader.column(a.freq_col);
  const std::size_t rate = reader.column(a.rate_col);
  if (reader.has_column(a.out_col))
    throw io::DataError(reader.path() + ": already has a column '" + a.out_col + "'; name another with --out-col");
  const bool timed = !a.time_col.empty() && reader.has_column(a.time_col);
  const std::size_t time = timed ? reader.column(a.time_col) : 0;
  double last_time_s = -INFINITY;
  io::OutputFile out(a.out);
  std::string& buf = out.buffer();
  reader.append_plain(buf);  // the header, as it was (plain comma-separated CSV)
  buf += ',';
  buf += a.out_col;
  buf += '\n';
  while (reader.next()) {
    if (timed) {
      const double t = reader.number(time);
      if (!(t > last_time_s))
        reader.fail(time, "time does not increase (" + io::format_number(t) + " after " +
                              io::format_number(last_time_s) + ")");
      last_time_s = t;
    }
    const auto sample = compensate(reader.number(freq), reader.number(rate));
    if (!std::isfinite(sample.rate)) reader.fail(std::isfinite(sample.bias) ? rate : freq, "compensated rate is not finite");
    reader.append_plain(buf);
    buf += ',';
    io::append_number(buf, sample.rate);
    buf += '\n';
    out.flush_if_large();
  }
  if (compensate.samples() == 0) throw io::DataError(reader.path() + ": header only, no data rows");
  out.commit();
  const auto n = compensate.samples(), outside = compensate.out_of_range();
  fmt::print(stderr,
             "resotherm compensate: {} samples, {} out of the calibrated range {:.6f} .. {:.6f} Hz ({:.3g} %), "
             "compensated anyway\n",
             n, outside, doc.freq_min_hz, doc.freq_max_hz, 100.0 * static_cast<double>(outside) / static_cast<double>(n));
  return exit_ok;
}

}  // namespace

void add_compensate_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand(
      "compensate",
      "Remove the temperature-dependent bias sample by sample, eq. (17): rate − q((f − f0)/k).\n"
      "Streams (bounded memory); the input columns are passed through and the compensated rate\n"
      "appended. Samples outside the calibrated frequency range are compensated, counted and\n"
      "reported on stderr.");
  auto a = std::make_shared<CompensateArgs>();
  sub->add_option("--model", a->model, "Model from `resotherm calibrate` (MODEL.json)")->required();
  sub->add_option("--input", a->input, "Gyro log CSV ('-' = stdin)")->required();
  sub->add_option("--out", a->out, "Output CSV ('-' = stdout)")->required();
  sub->add_option("--freq-col", a->freq_col, "Resonance frequency column, Hz")->capture_default_str();
  sub->add_option("--rate-col", a->rate_col, "Gyro rate column")->capture_default_str();
  sub->add_option("--out-col", a->out_col, "Name of the compensated rate column")->capture_default_str();
  sub->add_option("--time-col", a->time_col,
                  "Time column, checked to increase strictly if the input has it ('' = no check)")
      ->capture_default_str();
  sub->add_option("--delimiter", a->delimiter, "Input delimiter: ',', ';' or 'tab' (default: from a sep= line, else detected from the header)");
  sub->footer("Example:\n  resotherm compensate --model model.json --input run.csv --out run_comp.csv");
  sub->callback([&run, a] { run = [a] { return run_compensate(*a); }; });
}

}  // namespace resotherm::app
