#include "resotherm/io/ulog_writer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "resotherm/error.hpp"

namespace resotherm::io {
namespace {

void put_le(std::string& out, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// v as an integer type I: a value outside I's range (or NaN) would be
// undefined behaviour in the cast, so it is refused.
template <typename I>
I integer(double v) {
  if (!(v >= static_cast<double>(std::numeric_limits<I>::min()) && v < std::ldexp(1.0, std::numeric_limits<I>::digits)))
    throw DataError(fmt::format("ULog data message: {} is outside the field's integer range", v));
  return static_cast<I>(v);
}

// The value as the field's type, little endian.
void put_value(std::string& out, UlogType type, double v) {
  switch (type) {
    case UlogType::int8:
    case UlogType::boolean:
    case UlogType::character: return put_le(out, static_cast<std::uint8_t>(integer<std::int8_t>(v)), 1);
    case UlogType::uint8: return put_le(out, integer<std::uint8_t>(v), 1);
    case UlogType::int16: return put_le(out, static_cast<std::uint16_t>(integer<std::int16_t>(v)), 2);
    case UlogType::uint16: return put_le(out, integer<std::uint16_t>(v), 2);
    case UlogType::int32: return put_le(out, static_cast<std::uint32_t>(integer<std::int32_t>(v)), 4);
    case UlogType::uint32: return put_le(out, integer<std::uint32_t>(v), 4);
    case UlogType::int64: return put_le(out, static_cast<std::uint64_t>(integer<std::int64_t>(v)), 8);
    case UlogType::uint64: return put_le(out, integer<std::uint64_t>(v), 8);
    case UlogType::float32: return put_le(out, std::bit_cast<std::uint32_t>(static_cast<float>(v)), 4);
    case UlogType::float64: return put_le(out, std::bit_cast<std::uint64_t>(v), 8);
  }
}

}  // namespace

UlogWriter::UlogWriter(std::uint64_t start_timestamp_us) {
  out_ = std::string("ULog\x01\x12\x35", 7);
  out_.push_back('\x01');  // file version 1
  put_le(out_, start_timestamp_us, 8);
  message('B', std::string(40, '\0'));  // no compat, no incompat flags, no appended data
}

void UlogWriter::message(char type, std::string_view body) { append_message(out_, type, body); }

void UlogWriter::append_message(std::string& out, char type, std::string_view body) {
  if (body.size() > 65535) throw DataError("ULog message longer than 65535 bytes");
  put_le(out, body.size(), 2);
  out.push_back(type);
  out.append(body);
}

void UlogWriter::start_data() {
  if (data_started_) return;
  out_ += subscriptions_;
  subscriptions_.clear();
  data_started_ = true;
}

void UlogWriter::info(std::string_view key, std::string_view value) {
  if (!topics_.empty()) throw RequestError("UlogWriter::info after the first topic");
  const std::string k = fmt::format("char[{}] {}", value.size(), key);
  if (k.size() > 255) throw DataError("ULog info key longer than 255 bytes");
  std::string body(1, static_cast<char>(k.size()));
  body += k;
  body += value;
  message('I', body);
}

std::uint16_t UlogWriter::add_topic(std::string_view name, const std::vector<UlogFieldSpec>& fields, std::uint8_t multi_id) {
  if (fields.empty() || fields.front().name != "timestamp" || fields.front().type != UlogType::uint64 ||
      fields.front().array_size != 0)
    throw RequestError("a ULog topic's first field is uint64_t timestamp");
  if (topics_.size() >= 65535) throw DataError("more than 65535 ULog subscriptions");
  if (std::find(formats_.begin(), formats_.end(), name) == formats_.end()) {
    if (data_started_)
      throw RequestError(fmt::format("UlogWriter: topic {}'s format after the data began (formats belong to the "
                                     "definitions section: add every topic first)", name));
    std::string body = std::string(name) + ":";
    for (const UlogFieldSpec& f : fields)
      body += f.array_size ? fmt::format("{}[{}] {};", type_name(f.type), f.array_size, f.name)
                           : fmt::format("{} {};", type_name(f.type), f.name);
    message('F', body);
    formats_.emplace_back(name);
  }
  const auto msg_id = static_cast<std::uint16_t>(topics_.size());
  std::string body(1, static_cast<char>(multi_id));
  put_le(body, msg_id, 2);
  body += name;
  // Subscriptions open the data section: held back until the data begins,
  // so that every format stays in the definitions (pyulog reads no other way).
  append_message(data_started_ ? out_ : subscriptions_, 'A', body);
  Topic t;
  for (const UlogFieldSpec& f : fields) t.scalars.insert(t.scalars.end(), std::max<std::size_t>(f.array_size, 1), f.type);
  topics_.push_back(std::move(t));
  return msg_id;
}

void UlogWriter::data(std::uint16_t msg_id, std::span<const double> values) {
  const Topic& t = topics_.at(msg_id);
  if (values.size() != t.scalars.size())
    throw RequestError(fmt::format("ULog data message: {} values for {} fields", values.size(), t.scalars.size()));
  std::string body;
  put_le(body, msg_id, 2);
  for (std::size_t i = 0; i < values.size(); ++i) put_value(body, t.scalars[i], values[i]);
  start_data();
  message('D', body);
}

void UlogWriter::log_message(char level, std::uint64_t timestamp_us, std::string_view text) {
  std::string body(1, level);
  put_le(body, timestamp_us, 8);
  body += text;
  start_data();
  message('L', body);
}

}  // namespace resotherm::io
