// hdev (non-overlapping), ohdev, mtie and tierms against Stable32's tables
// for four phase records (allan-reference/: PHASE.DAT, a caesium clock, a
// GPS receiver, a counter's noise floor), and adev, oadev, mdev and tdev for
// the last three (PHASE.DAT's: allan_deviation_reference_test.cpp): every printed value within half a
// unit of its last digit (+1e-7 relative for Stable32's own rounding, as in
// allan_deviation_reference_test.cpp), n_terms exact, from the rates
// (differences) and, for mtie and tierms, from the phase itself.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "analysis/stable32_reference.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/time_interval_error.hpp"

namespace resotherm::analysis {
namespace {

using test::shared_data;
using test::Stable32Row;

const std::vector<double>& phase(const std::string& set) {
  static std::map<std::string, std::vector<double>> cache;
  auto it = cache.find(set);
  if (it == cache.end()) it = cache.emplace(set, test::reference_phase(set)).first;
  return it->second;
}

std::vector<std::size_t> factors(const std::vector<Stable32Row>& rows) {
  std::vector<std::size_t> m;
  for (const auto& r : rows) m.push_back(r.m);
  return m;
}

void expect_rows(const DeviationResult& r, const std::vector<Stable32Row>& rows, bool check_terms = true) {
  ASSERT_EQ(r.m.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("m = " + std::to_string(rows[i].m));
    EXPECT_EQ(r.m[i], rows[i].m);
    if (check_terms) {
      EXPECT_EQ(r.n_terms[i], rows[i].n_terms);
    }
    EXPECT_NEAR(r.deviation[i], rows[i].sigma, rows[i].sigma_half_unit + 1e-7 * rows[i].sigma);
  }
}

struct Case {
  const char* set;
  const char* file;  // under allan-reference/
  Statistic stat;
};

// Each file's '# Sigma Type' header says which Hadamard it is.
const Case hadamard_cases[] = {
    {"phasedat", "phasedat/phase_dat_hdev.txt", Statistic::hdev},
    {"phasedat", "phasedat/phase_dat_hdev_octave.txt", Statistic::hdev},
    {"phasedat", "phasedat/phase_dat_ohdev.txt", Statistic::ohdev},
    {"Cs5071A", "Cs5071A/hdev_all.txt", Statistic::hdev},
    {"Cs5071A", "Cs5071A/hdev_decade.txt", Statistic::hdev},
    {"Cs5071A", "Cs5071A/ohdev_all.txt", Statistic::ohdev},
    {"Cs5071A", "Cs5071A/ohdev_decade.txt", Statistic::ohdev},
    {"gps", "gps/stable32_HDEV_octave.txt", Statistic::hdev},
    {"gps", "gps/stable32_OHDEV_octave.txt", Statistic::ohdev},
    {"tic", "tic/tic_hdev.txt", Statistic::hdev},
    {"tic", "tic/tic_ohdev.txt", Statistic::ohdev},
};

TEST(Stable32Hadamard, NonOverlappingAndOverlappingTablesOfFourRecordsMatch) {
  for (const Case& c : hadamard_cases) {
    SCOPED_TRACE(c.file);
    const auto rows = test::read_stable32(shared_data("allan-reference/") + c.file);
    ASSERT_FALSE(rows.empty());
    const auto y = test::differences(phase(c.set));
    ASSERT_GT(y.size(), 900u);
    expect_rows(deviation(c.stat, centred_phase(y, 1.0), factors(rows)), rows);
  }
}

// The tables no other C++ test reads (the Python suite samples them): the
// caesium clock at every τ and by decade, the GPS receiver, the counter.
const Case classic_cases[] = {
    {"Cs5071A", "Cs5071A/adev_all.txt", Statistic::adev},     {"Cs5071A", "Cs5071A/adev_decade.txt", Statistic::adev},
    {"Cs5071A", "Cs5071A/oadev_all.txt", Statistic::oadev},   {"Cs5071A", "Cs5071A/oadev_decade.txt", Statistic::oadev},
    {"Cs5071A", "Cs5071A/mdev_all.txt", Statistic::mdev},     {"Cs5071A", "Cs5071A/mdev_decade.txt", Statistic::mdev},
    {"Cs5071A", "Cs5071A/tdev_all.txt", Statistic::tdev},     {"Cs5071A", "Cs5071A/tdev_decade.txt", Statistic::tdev},
    {"gps", "gps/stable32_ADEV_decade.txt", Statistic::adev}, {"gps", "gps/stable32_OADEV_octave.txt", Statistic::oadev},
    {"gps", "gps/stable32_MDEV_octave.txt", Statistic::mdev}, {"gps", "gps/stable32_TDEV_octave.txt", Statistic::tdev},
    {"tic", "tic/tic_adev.txt", Statistic::adev},             {"tic", "tic/tic_oadev.txt", Statistic::oadev},
    {"tic", "tic/tic_mdev.txt", Statistic::mdev},             {"tic", "tic/tic_tdev.txt", Statistic::tdev},
};

TEST(Stable32Classic, AllanModifiedAndTimeDeviationTablesOfThreeRecordsMatch) {
  for (const Case& c : classic_cases) {
    SCOPED_TRACE(c.file);
    const auto rows = test::read_stable32(shared_data("allan-reference/") + c.file);
    ASSERT_FALSE(rows.empty());
    expect_rows(deviation(c.stat, centred_phase(test::differences(phase(c.set)), 1.0), factors(rows)), rows);
  }
}

const Case tie_cases[] = {
    {"phasedat", "phasedat/phase_dat_mtie.txt", Statistic::mtie},
    {"phasedat", "phasedat/phase_dat_tierms.txt", Statistic::tierms},
    {"Cs5071A", "Cs5071A/mtie_all.txt", Statistic::mtie},
    {"Cs5071A", "Cs5071A/mtie_fast.txt", Statistic::mtie},
    {"Cs5071A", "Cs5071A/mtie_decade.txt", Statistic::mtie},
    {"Cs5071A", "Cs5071A/tierms_all.txt", Statistic::tierms},
    {"Cs5071A", "Cs5071A/tierms_decade.txt", Statistic::tierms},
    {"tic", "tic/tic_tierms.txt", Statistic::tierms},
};

// Stable32's MTIE decade table prints the record's length (556990) as '#'
// for every τ; its other MTIE tables print the window count N + 1 − m, as
// we do (and tierms everywhere). mtie_fast.txt is Stable32's "fast" MTIE: it
// evaluates only windows of 2^k points (m = 2^k − 1), where the binary
// decomposition is exact, and equals mtie_all.txt row by row.
bool prints_window_count(const Case& c) { return std::string(c.file) != "Cs5071A/mtie_decade.txt"; }

TEST(Stable32TimeIntervalError, MtieAndTiermsTablesMatchFromPhaseAndFromRates) {
  for (const Case& c : tie_cases) {
    SCOPED_TRACE(c.file);
    const auto rows = test::read_stable32_tie(shared_data("allan-reference/") + c.file);
    ASSERT_FALSE(rows.empty());
    const auto& x = phase(c.set);
    const auto m = factors(rows);
    {
      SCOPED_TRACE("angle (phase) input");
      expect_rows(time_interval_error(c.stat, x, 1.0, m), rows, prints_window_count(c));
    }
    {
      SCOPED_TRACE("rate input");
      expect_rows(deviation(c.stat, centred_phase(test::differences(x), 1.0), m), rows, prints_window_count(c));
    }
  }
}

TEST(Stable32TimeIntervalError, TheDecadeMtieTablePrintsTheRecordLengthAsCount) {
  for (const auto& r : test::read_stable32_tie(shared_data("allan-reference/Cs5071A/mtie_decade.txt")))
    EXPECT_EQ(r.n_terms, phase("Cs5071A").size());
}

}  // namespace
}  // namespace resotherm::analysis
