#include <gtest/gtest.h>

#include "resotherm/analysis/tau_grid.hpp"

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
  EXPECT_THROW(averaging_factors(parse_tau_spec("0.25"), Statistic::oadev, 1000, 0.5), std::invalid_argument);
  const auto moved = off_grid_taus(parse_tau_spec("0.75,1,1.2"), Statistic::oadev, 0.5);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_EQ(moved[0].asked_s, 0.75);
  EXPECT_EQ(moved[0].used_s, 1.0);
  EXPECT_EQ(moved[1].used_s, 1.0);
  EXPECT_TRUE(off_grid_taus(spec, Statistic::oadev, 0.5).empty());
  EXPECT_THROW(averaging_factors(parse_tau_spec("0.2"), Statistic::oadev, 1000, 0.5), std::invalid_argument);  // m = 0
  EXPECT_THROW(averaging_factors(parse_tau_spec("600"), Statistic::oadev, 1000, 1.0), std::invalid_argument);
  EXPECT_THROW(parse_tau_spec("ten"), std::invalid_argument);
  EXPECT_THROW(parse_tau_spec("dense:0"), std::invalid_argument);
  EXPECT_THROW(parse_tau_spec("-1"), std::invalid_argument);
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

}  // namespace
}  // namespace resotherm::analysis
