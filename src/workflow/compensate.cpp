#include "resotherm/workflow/compensate.hpp"

#include <cmath>

#include "resotherm/core/compensator.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::workflow {

CompensateSummary compensate_file(const CompensateRequest& a) {
  const model::GyroModel model = io::read_model(a.model_path);
  core::Compensator<double> compensate(io::to_core<double>(model.axis()));
  io::CsvReader reader(a.input);
  const std::size_t freq = reader.column(a.freq_col);
  const std::size_t rate = reader.column(a.rate_col);
  if (reader.has_column(a.out_col))
    throw io::DataError(reader.path() + ": already has a column '" + a.out_col + "'; name another output column");
  const bool timed = !a.time_col.empty() && reader.has_column(a.time_col);
  const std::size_t time = timed ? reader.column(a.time_col) : 0;
  double last_time_s = -INFINITY;
  io::OutputFile out(a.out);
  std::string& buf = out.buffer();
  buf.append(reader.line());  // the header, as it was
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
    const auto sample = compensate(reader.number(freq), reader.number(rate));  // eq. (17)
    buf.append(reader.line());
    buf += ',';
    io::append_number(buf, sample.rate);
    buf += '\n';
    out.flush_if_large();
  }
  if (compensate.samples() == 0) throw io::DataError(reader.path() + ": header only, no data rows");
  out.commit();
  return {compensate.samples(), compensate.out_of_range(), model.axis().range.freq_min_hz,
          model.axis().range.freq_max_hz};
}

}  // namespace resotherm::workflow
