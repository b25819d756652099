#include <gtest/gtest.h>

#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

using M = std::vector<std::size_t>;

TEST(TauGrid, OctaveGoesToAQuarterOfTheRecord) {
  EXPECT_EQ(averaging_factors({}, Statistic::oadev, 1000, 1.0), (M{1, 2, 4, 8, 16, 32, 64, 128}));
  EXPECT_EQ(averaging_factors({}, Statistic::oadev, 1024, 1.0), (M{1, 2, 4, 8, 16, 32, 64, 128, 256}));
}

TEST(TauGrid, DecadeIsStable32s124) {
  EXPECT_EQ(averaging_factors(parse_tau_spec("decade"), Statistic::mdev, 1000, 1.0),
            (M{1, 2, 4, 10, 20, 40, 100, 200}));
}

TEST(TauGrid, DenseIsLogSpacedAndDistinct) {
  const auto m = averaging_factors(parse_tau_spec("dense:10"), Statistic::oadev, 400, 1.0);
  EXPECT_EQ(m, (M{1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32, 40, 50, 63, 79, 100}));
  EXPECT_EQ(parse_tau_spec("dense").per_decade, 10);
}

TEST(TauGrid, AllIsEveryFactor) {
  const auto m = averaging_factors(parse_tau_spec("all"), Statistic::hdev, 100, 1.0);
  ASSERT_EQ(m.size(), 25u);
  EXPECT_EQ(m.front(), 1u);
  EXPECT_EQ(m.back(), 25u);
}

TEST(TauGrid, AListIsRoundedToTheSampleGridSortedAndChecked) {
  const auto spec = parse_tau_spec("10,0.5,1");
  EXPECT_EQ(averaging_factors(spec, Statistic::oadev, 1000, 0.5), (M{1, 2, 20}));
  // Off the sample grid: rounded to the nearest m (as allantools), and named for a note.
  EXPECT_EQ(averaging_factors(parse_tau_spec("0.75,1.2"), Statistic::oadev, 1000, 0.5), (M{2}));
  // Half-way ties to even, as numpy.round: 2.5 and 4.5 steps are m = 2 and 4, half a step none.
  EXPECT_EQ(averaging_factors(parse_tau_spec("1.25,2.25,1.75"), Statistic::oadev, 1000, 0.5), (M{2, 4}));
  EXPECT_THROW(averaging_factors(parse_tau_spec("0.25"), Statistic::oadev, 1000, 0.5), resotherm::DataError);
  const auto moved = off_grid_taus(parse_tau_spec("0.75,1,1.2"), Statistic::oadev, 0.5);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_EQ(moved[0].asked_s, 0.75);
  EXPECT_EQ(moved[0].used_s, 1.0);
  EXPECT_EQ(moved[1].used_s, 1.0);
  EXPECT_TRUE(off_grid_taus(spec, Statistic::oadev, 0.5).empty());
  EXPECT_THROW(averaging_factors(parse_tau_spec("0.2"), Statistic::oadev, 1000, 0.5), resotherm::DataError);  // m = 0
  EXPECT_THROW(averaging_factors(parse_tau_spec("600"), Statistic::oadev, 1000, 1.0), resotherm::DataError);
  EXPECT_THROW(parse_tau_spec("ten"), resotherm::RequestError);
  EXPECT_THROW(parse_tau_spec("dense:0"), resotherm::RequestError);
  EXPECT_THROW(parse_tau_spec("-1"), resotherm::RequestError);
}

TEST(TauGrid, TermCountsAreStable32s) {
  // PHASE.DAT (1000 frequency samples): adev 499 at m=2, oadev 997, mdev 996, ohdev 995, hdev 498.
  EXPECT_EQ(n_terms(Statistic::adev, 1000, 2), 499u);
  EXPECT_EQ(n_terms(Statistic::oadev, 1000, 2), 997u);
  EXPECT_EQ(n_terms(Statistic::mdev, 1000, 2), 996u);
  EXPECT_EQ(n_terms(Statistic::tdev, 1000, 2), 996u);
  EXPECT_EQ(n_terms(Statistic::ohdev, 1000, 2), 995u);
  EXPECT_EQ(n_terms(Statistic::hdev, 1000, 2), 498u);  // non-overlapping: ⌊N/m⌋ − 2
  EXPECT_EQ(n_terms(Statistic::oadev, 10, 6), 0u);
}

// A τ list that does not parse is a request that cannot be met (exit 2 in
// the command); a τ the record cannot give is bad data (the command adds the
// file). The messages are the command's, byte for byte.
TEST(TauGrid, TellsARequestFromARecordThatCannotGiveIt) {
  const auto what = [](auto job) -> std::string {
    try {
      job();
    } catch (const resotherm::Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(what([] { (void)parse_tau_spec("ten"); }), "taus: 'ten' is not a number");
  EXPECT_EQ(what([] { (void)parse_tau_spec("dense;4"); }), "taus: expected dense or dense:N, got 'dense;4'");
  EXPECT_EQ(what([] { (void)averaging_factors(parse_tau_spec("0.25"), Statistic::oadev, 1000, 0.5); }),
            "tau 0.250000 s is at most half of tau0 = 0.500000 s: no averaging factor");
  EXPECT_EQ(what([] { (void)averaging_factors(parse_tau_spec("0.1"), Statistic::theo1, 1000, 0.5); }),
            "tau 0.100000 s is at most half of 0.75 * tau0 = 0.375000 s: no averaging factor");
  EXPECT_EQ(what([] { (void)averaging_factors(parse_tau_spec("600"), Statistic::oadev, 1000, 1.0); }),
            "tau 600.000000 s needs more than the 1000 samples there are for oadev");
  EXPECT_EQ(what([] { (void)averaging_factors(parse_tau_spec("8"), Statistic::theo1, 1000, 1.0); }),
            "tau 8.000000 s is not 0.75 * m * tau0 with m even and >= 10 (theo1)");
  EXPECT_EQ(what([] { (void)averaging_factors(parse_tau_spec("octave"), Statistic::oadev, 1, 1.0); }),
            "too few samples (1) for oadev");
}

}  // namespace
}  // namespace resotherm::analysis
