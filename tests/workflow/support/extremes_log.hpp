#pragma once
// A ULog topic "probe" holding every integer type at its extremes (beyond
// double's 2^53 for 64 bits), a constant device_id and a float32 field.
#include <string>

#include "resotherm/io/ulog_writer.hpp"

namespace resotherm::test {

inline std::string extremes_log() {
  using io::UlogType;
  io::UlogWriter w;
  const auto id = w.add_topic("probe", {{UlogType::uint64, "timestamp"}, {UlogType::int16, "i16"},
                                        {UlogType::int64, "i64"}, {UlogType::uint32, "device_id"},
                                        {UlogType::float32, "x"}});
  const double a[] = {1000000, -32768, -9.2233720368547758e18, 4294967295.0, 0.1};
  const double b[] = {1200000, 32767, 9007199254740993.0 /* 2^53 + 1: a double holds 2^53 */, 4294967295.0, -2.5};
  w.data(id, a);
  w.data(id, b);
  return w.bytes();
}

}  // namespace resotherm::test
