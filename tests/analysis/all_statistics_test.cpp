// analysis::all_statistics: every Statistic has exactly one row, names are
// unique and parse back, and the properties agree with the definitions.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "resotherm/analysis/deviation.hpp"

namespace {

using namespace resotherm::analysis;

TEST(AllStatistics, EveryStatisticHasOneRowAndItsNameParsesBack) {
  std::set<Statistic> seen;
  std::set<std::string> names;
  for (const auto& s : all_statistics) {
    EXPECT_TRUE(seen.insert(s.statistic).second) << s.name;
    EXPECT_TRUE(names.insert(std::string(s.name)).second) << s.name;
    EXPECT_EQ(&statistic_info(s.statistic), &s) << s.name;
    EXPECT_EQ(name(s.statistic), s.name);
    ASSERT_NE(statistic_named(s.name), nullptr) << s.name;
    EXPECT_EQ(statistic_named(s.name)->statistic, s.statistic);
    EXPECT_FALSE(s.long_name.empty()) << s.name;
    EXPECT_FALSE(s.citation.empty()) << s.name;
  }
  // The enumeration runs from adev to gradev: each value has its row.
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(Statistic::gradev) + 1);
  EXPECT_EQ(statistic_named("nodev"), nullptr);
  EXPECT_EQ(statistic_named("OADEV"), nullptr);
}

TEST(AllStatistics, TheDefaultComesFirstAndTheListJoinsInTableOrder) {
  EXPECT_EQ(all_statistics[0].statistic, Statistic::oadev);
  const std::string list = statistic_names(", ");
  EXPECT_EQ(list.rfind("oadev, adev, mdev, tdev, ", 0), 0u) << list;
  EXPECT_EQ(list.substr(list.size() - 8), ", gradev");
}

TEST(AllStatistics, PropertiesFollowTheDefinitions) {
  for (const auto& s : all_statistics) {
    const bool tie = s.statistic == Statistic::mtie || s.statistic == Statistic::tierms;
    EXPECT_EQ(s.time_interval_error, tie) << s.name;
    EXPECT_EQ(is_time_interval_error(s.statistic), tie) << s.name;
    const bool times_s = tie || s.statistic == Statistic::tdev || s.statistic == Statistic::ttotdev;
    EXPECT_EQ(s.unit_times_s, times_s) << s.name;
  }
}

}  // namespace
