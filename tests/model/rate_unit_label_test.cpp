#include "resotherm/model/rate_unit_label.hpp"

#include <gtest/gtest.h>

namespace {

using resotherm::core::RateUnit;
using resotherm::model::RateUnitLabel;
using resotherm::model::rate_unit_label;

TEST(RateUnitLabel, KnownSpellingsAreTheUnitPrintedAsItsSymbol) {
  for (const auto& s : resotherm::core::rate_unit_spellings) {
    const RateUnitLabel l = rate_unit_label(s.name);
    EXPECT_EQ(l, (RateUnitLabel{s.unit, {}})) << s.name;
    EXPECT_EQ(symbol(l), resotherm::core::symbol(s.unit)) << s.name;
  }
  EXPECT_EQ(symbol(rate_unit_label("dph")), "°/h");
}

TEST(RateUnitLabel, OtherTextIsTheLabelOfAnUnknownUnit) {
  const RateUnitLabel l = rate_unit_label("unit of column 'rate_comp'");
  EXPECT_EQ(l.unit, RateUnit::unknown);
  EXPECT_EQ(symbol(l), "unit of column 'rate_comp'");
  EXPECT_EQ(rate_unit_label("Deg/s").unit, RateUnit::unknown);  // spelled exactly, as rate_unit_from_name
  EXPECT_EQ(rate_unit_label(""), RateUnitLabel{});
  EXPECT_EQ(symbol(RateUnitLabel{}), "");
}

}  // namespace
