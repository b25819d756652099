// Write the HTML report of the calibration and the run: report/index.html.
#include <cstdio>
#include <exception>

#include "resotherm/workflow/report.hpp"

int main() try {
  using namespace resotherm;
  workflow::ReportRequest request;
  request.model_path = "model.json";
  request.chamber_path = "chamber.csv";
  request.run_path = "run.csv";
  const workflow::ReportSummary s = workflow::write_report(request, "report");
  std::printf("%s: %zu figures, bias stability %.4g -> %.4g %s at %g s\n", s.index.string().c_str(), s.figures,
              s.stability_before, s.stability_after, s.rate_unit.c_str(), s.tau_s);
  return s.figures >= 4 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "write_report: %s\n", e.what());
  return 1;
}
