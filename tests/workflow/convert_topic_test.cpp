#include "resotherm/workflow/convert_topic.hpp"

#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "workflow/support/extremes_log.hpp"

namespace {

using resotherm::test::extremes_log;
using resotherm::test::read_file;
using resotherm::test::scratch_dir;
using resotherm::test::write_file;

TEST(ConvertTopic, ConvertWritesExactIntegers) {
  const auto dir = scratch_dir();
  write_file(dir / "x.ulg", extremes_log());
  const std::string line = resotherm::workflow::convert_topic((dir / "x.ulg").string(), "probe", (dir / "x.csv").string());
  EXPECT_EQ(line, "convert: 2 rows of probe:0 (5 fields) -> " + (dir / "x.csv").string());
  EXPECT_EQ(read_file(dir / "x.csv"),
            "timestamp,i16,i64,device_id,x\n"
            "1000000,-32768,-9223372036854775808,4294967295,0.1\n"
            "1200000,32767,9007199254740992,4294967295,-2.5\n");
}

}  // namespace
