#include "resotherm/io/ulog_reader.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string_view>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "resotherm/io/data_error.hpp"

namespace resotherm::io {
namespace {

constexpr std::uint8_t magic[7] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};  // "ULog" 01 12 35
constexpr std::uint8_t sync_magic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t header_bytes = 16;
constexpr std::size_t message_header_bytes = 3;  // uint16 size, uint8 type
// Deeper nesting than PX4 ever writes: a format that contains itself.
constexpr int max_nesting = 16;
// A data message's payload is at most 65535 bytes, 2 of them the msg_id.
constexpr std::size_t max_row_bytes = 65535 - 2;
// Flattened fields over all topics: PX4 logs hold some 10^4; a bound keeps
// a hostile file's many instances of a huge format from exhausting memory.
constexpr std::size_t max_fields_total = std::size_t{1} << 20;

struct TypeInfo {
  std::string_view name;
  UlogType type;
  std::size_t bytes;
};
constexpr TypeInfo types[] = {
    {"int8_t", UlogType::int8, 1},     {"uint8_t", UlogType::uint8, 1},   {"int16_t", UlogType::int16, 2},
    {"uint16_t", UlogType::uint16, 2}, {"int32_t", UlogType::int32, 4},   {"uint32_t", UlogType::uint32, 4},
    {"int64_t", UlogType::int64, 8},   {"uint64_t", UlogType::uint64, 8}, {"float", UlogType::float32, 4},
    {"double", UlogType::float64, 8},  {"bool", UlogType::boolean, 1},    {"char", UlogType::character, 1}};

const TypeInfo* find_type(std::string_view name) {
  for (const TypeInfo& t : types)
    if (t.name == name) return &t;
  return nullptr;
}

std::size_t type_bytes(UlogType type) {
  for (const TypeInfo& t : types)
    if (t.type == type) return t.bytes;
  return 0;
}

// Little-endian unsigned integer of `n` bytes at p (ULog is little endian
// whatever the host).
std::uint64_t le(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

double decode(UlogType type, const std::uint8_t* p) {
  switch (type) {
    case UlogType::int8:
    case UlogType::boolean:    // pyulog reads bool and char as int8
    case UlogType::character: return static_cast<std::int8_t>(p[0]);
    case UlogType::uint8: return p[0];
    case UlogType::int16: return static_cast<std::int16_t>(le(p, 2));
    case UlogType::uint16: return static_cast<double>(le(p, 2));
    case UlogType::int32: return static_cast<std::int32_t>(le(p, 4));
    case UlogType::uint32: return static_cast<double>(le(p, 4));
    case UlogType::int64: return static_cast<double>(static_cast<std::int64_t>(le(p, 8)));
    case UlogType::uint64: return static_cast<double>(le(p, 8));
    case UlogType::float32: return std::bit_cast<float>(static_cast<std::uint32_t>(le(p, 4)));
    case UlogType::float64: return std::bit_cast<double>(le(p, 8));
  }
  return 0.0;
}

// One field of a format message: "float[3] gyro_rad".
struct FormatField {
  std::string type;
  std::size_t array_size = 0;  // 0: not an array
  std::string name;
};

class Parser {
 public:
  Parser(std::span<const std::uint8_t> bytes, const std::string& path, const UlogOptions& options)
      : b_(bytes), path_(shown_path(path)), opt_(options) {}

  UlogLog run();

 private:
  [[noreturn]] void fail(std::size_t offset, std::string_view what) const {
    throw DataError(fmt::format("{}: byte {}: {}", path_, offset, what));
  }
  std::string text(std::size_t from, std::size_t n) const {
    return std::string(reinterpret_cast<const char*>(b_.data() + from), n);
  }
  // Reads the messages from pos_ up to `end` (exclusive); with `cut` a
  // message that runs past `end` ends the stretch (appended data: the
  // logger's last message before the offset may be incomplete).
  void read_messages(std::size_t end, bool cut);
  void message(std::uint8_t type, std::size_t at, std::size_t body, std::size_t size);
  void flag_bits(std::size_t at, std::size_t body, std::size_t size);
  void format(std::size_t at, std::size_t body, std::size_t size);
  void info(std::uint8_t type, std::size_t at, std::size_t body, std::size_t size);
  void add_logged(std::size_t at, std::size_t body, std::size_t size);
  void data(std::size_t at, std::size_t body, std::size_t size);
  void flatten(const std::string& type, const std::string& prefix, int depth, std::size_t at, UlogTopic& topic,
               std::size_t& offset);

  std::span<const std::uint8_t> b_;
  std::string path_;
  const UlogOptions& opt_;
  UlogLog log_;
  std::size_t pos_ = header_bytes;
  bool first_message_ = true;
  bool in_data_ = false;
  std::map<std::string, std::vector<FormatField>, std::less<>> formats_;
  std::map<std::uint16_t, std::size_t> subscribed_;  // msg_id -> index in topics_
  std::vector<UlogTopic> topics_;
  std::vector<bool> keep_;                            // per topic: its rows are kept
  std::vector<std::size_t> full_bytes_;               // per topic: with trailing padding
  std::vector<bool> data_seen_;                       // per topic: a data message read
  std::uint64_t last_timestamp_us_ = 0;
  std::size_t fields_total_ = 0;
};

UlogLog Parser::run() {
  if (b_.size() < header_bytes) fail(b_.size(), fmt::format("file of {} bytes is shorter than the 16-byte ULog header", b_.size()));
  if (!std::equal(std::begin(magic), std::end(magic), b_.begin()))
    fail(0, "not a ULog file (no 'ULog' magic bytes 55 4c 6f 67 01 12 35 at its start)");
  log_.path = path_;
  log_.version = b_[7];
  log_.start_timestamp_us = le(b_.data() + 8, 8);
  last_timestamp_us_ = log_.start_timestamp_us;
  // The flag bits come first (PX4's ULog document, "Flag Bits Message"):
  // with appended data (incompat bit 0) the data section is read up to
  // each offset, the rest of it skipped, then from the offset on.
  if (b_.size() - pos_ >= message_header_bytes && b_[pos_ + 2] == 'B')
    read_messages(std::min(b_.size(), pos_ + message_header_bytes + static_cast<std::size_t>(le(b_.data() + pos_, 2))), false);
  if ((log_.incompat_flags[0] & 1) != 0)
    for (const std::uint64_t offset : log_.appended_offsets) {
      if (offset < pos_ || offset > b_.size())
        fail(pos_, fmt::format("corrupted: appended-data offset {} is outside the data section ({}..{})", offset, pos_, b_.size()));
      read_messages(static_cast<std::size_t>(offset), true);
      pos_ = static_cast<std::size_t>(offset);
    }
  read_messages(b_.size(), false);
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (!keep_[i] && data_seen_[i]) log_.unread_topics.push_back(topics_[i].name);
    if (keep_[i] && topics_[i].row_count() > 0) log_.topics.push_back(std::move(topics_[i]));
  }
  if (log_.topics.empty() && log_.unread_topics.empty()) {
    if (topics_.empty()) throw DataError(fmt::format("{}: no data: the ULog subscribes no topic", path_));
    throw DataError(fmt::format("{}: no data: none of its {} subscribed topics has a data message", path_, topics_.size()));
  }
  std::sort(log_.unread_topics.begin(), log_.unread_topics.end());
  log_.unread_topics.erase(std::unique(log_.unread_topics.begin(), log_.unread_topics.end()), log_.unread_topics.end());
  std::stable_sort(log_.topics.begin(), log_.topics.end(), [](const UlogTopic& a, const UlogTopic& c) {
    return a.name != c.name ? a.name < c.name : a.multi_id < c.multi_id;
  });
  return std::move(log_);
}

void Parser::read_messages(std::size_t end, bool cut) {
  while (pos_ < end) {
    const std::size_t at = pos_;
    if (end - at < message_header_bytes) {
      if (cut) return;
      fail(at, fmt::format("truncated: {} byte(s) left, less than a 3-byte message header", end - at));
    }
    const std::size_t size = static_cast<std::size_t>(le(b_.data() + at, 2));
    const std::uint8_t type = b_[at + 2];
    const std::size_t body = at + message_header_bytes;
    if (size > end - body) {
      if (cut) return;
      fail(at, fmt::format("truncated: message '{}' of {} bytes, {} left in the file", printable(std::string(1, static_cast<char>(type))), size, end - body));
    }
    if (type == 0 && size == 0) fail(at, "corrupted: a message of type 0 and size 0 (zeroed bytes)");
    message(type, at, body, size);
    first_message_ = false;
    pos_ = body + size;
  }
}

void Parser::message(std::uint8_t type, std::size_t at, std::size_t body, std::size_t size) {
  if (type == 'B') {
    if (!first_message_) fail(at, "corrupted: a flag-bits message that is not the first message");
    return flag_bits(at, body, size);
  }
  switch (type) {
    case 'F': return format(at, body, size);
    case 'I':
    case 'M':
    case 'P':
    case 'Q': return info(type, at, body, size);
    case 'A': in_data_ = true; return add_logged(at, body, size);
    case 'R': {
      in_data_ = true;
      if (size < 2) fail(at, fmt::format("corrupted: remove-logged message of {} bytes (needs 2)", size));
      subscribed_.erase(static_cast<std::uint16_t>(le(b_.data() + body, 2)));
      return;
    }
    case 'D': in_data_ = true; return data(at, body, size);
    case 'L':
    case 'C': {
      in_data_ = true;
      const std::size_t head = type == 'L' ? 9 : 11;  // level, [tag,] timestamp
      if (size < head)
        fail(at, fmt::format("corrupted: logging message '{}' of {} bytes (needs {})", static_cast<char>(type), size, head));
      if (!opt_.keep_messages) return;
      UlogMessage m;
      m.level = b_[body];
      m.tagged = type == 'C';
      if (m.tagged) m.tag = static_cast<std::uint16_t>(le(b_.data() + body + 1, 2));
      m.timestamp_us = le(b_.data() + body + head - 8, 8);
      m.text = text(body + head, size - head);
      log_.messages.push_back(std::move(m));
      return;
    }
    case 'O': {
      in_data_ = true;
      if (size < 2) fail(at, fmt::format("corrupted: dropout message of {} bytes (needs 2)", size));
      if (opt_.keep_messages)
        log_.dropouts.push_back({last_timestamp_us_, static_cast<std::uint16_t>(le(b_.data() + body, 2))});
      return;
    }
    case 'S': {
      in_data_ = true;
      if (size < 8 || !std::equal(std::begin(sync_magic), std::end(sync_magic), b_.begin() + static_cast<std::ptrdiff_t>(body)))
        fail(at, "corrupted: a sync message without the sync bytes");
      ++log_.syncs;
      return;
    }
    default:
      // Unknown types are skipped (the specification's rule for newer
      // loggers); one outside ASCII letters is corruption, not a new type.
      if (!((type >= 'A' && type <= 'Z') || (type >= 'a' && type <= 'z')))
        fail(at, fmt::format("corrupted: message type 0x{:02x} is not a ULog message type", type));
  }
}

void Parser::flag_bits(std::size_t at, std::size_t body, std::size_t size) {
  if (size < 40) fail(at, fmt::format("corrupted: flag-bits message of {} bytes (needs 40)", size));
  std::copy_n(b_.begin() + static_cast<std::ptrdiff_t>(body), 8, log_.compat_flags.begin());
  std::copy_n(b_.begin() + static_cast<std::ptrdiff_t>(body + 8), 8, log_.incompat_flags.begin());
  // Only bit 0 of the first incompat byte (appended data) is defined; any
  // other means a layout this reader does not know.
  if ((log_.incompat_flags[0] & ~1u) != 0 ||
      std::any_of(log_.incompat_flags.begin() + 1, log_.incompat_flags.end(), [](std::uint8_t f) { return f != 0; }))
    fail(at, "unknown incompatible flag bits set: the log uses a layout this reader does not know");
  std::vector<std::uint64_t> offsets;
  for (std::size_t i = 0; i < 3; ++i) offsets.push_back(le(b_.data() + body + 16 + 8 * i, 8));
  while (!offsets.empty() && offsets.back() == 0) offsets.pop_back();
  for (std::size_t i = 1; i < offsets.size(); ++i)
    if (offsets[i] <= offsets[i - 1]) fail(at, "corrupted: appended-data offsets that do not increase");
  log_.appended_offsets = std::move(offsets);
}

void Parser::format(std::size_t at, std::size_t body, std::size_t size) {
  const std::string t = text(body, size);
  const std::size_t colon = t.find(':');
  if (colon == std::string::npos || colon == 0) fail(at, "corrupted: format message without 'name:'");
  std::string name = t.substr(0, colon);
  std::vector<FormatField> fields;
  std::string_view rest = std::string_view(t).substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t semi = rest.find(';');
    const std::string_view item = rest.substr(0, semi);
    rest = semi == std::string_view::npos ? std::string_view{} : rest.substr(semi + 1);
    if (item.empty()) continue;
    const std::size_t space = item.find(' ');
    if (space == std::string_view::npos || space == 0 || space + 1 == item.size())
      fail(at, fmt::format("corrupted: format '{}': field '{}' is not 'type name'", printable(name), printable(item)));
    FormatField f;
    std::string_view type = item.substr(0, space);
    f.name = std::string(item.substr(space + 1));
    if (const std::size_t open = type.find('['); open != std::string_view::npos) {
      const std::size_t close = type.find(']', open);
      const char* first = type.data() + open + 1;
      const char* last = close == std::string_view::npos ? nullptr : type.data() + close;
      auto [end, ec] = last ? std::from_chars(first, last, f.array_size) : std::from_chars_result{first, std::errc::invalid_argument};
      if (ec != std::errc{} || end != last || f.array_size == 0 || f.array_size > max_row_bytes || close + 1 != type.size())
        fail(at, fmt::format("corrupted: format '{}': field '{}' has a bad array size", printable(name), printable(item)));
      type = type.substr(0, open);
    }
    f.type = std::string(type);
    fields.push_back(std::move(f));
  }
  formats_[std::move(name)] = std::move(fields);
}

void Parser::info(std::uint8_t type, std::size_t at, std::size_t body, std::size_t size) {
  std::size_t p = body, left = size;
  bool continued = false;
  if (type == 'M' || type == 'Q') {  // is_continued / default_types byte
    if (left < 1) fail(at, fmt::format("corrupted: message '{}' of 0 bytes", static_cast<char>(type)));
    continued = b_[p] != 0;
    ++p;
    --left;
  }
  if (left < 1 || b_[p] > left - 1)
    fail(at, fmt::format("corrupted: message '{}': its key length runs past the message", static_cast<char>(type)));
  const std::size_t key_len = b_[p];
  const std::string key = text(p + 1, key_len);
  const std::size_t value_at = p + 1 + key_len, value_bytes = left - 1 - key_len;
  const std::size_t space = key.find(' ');
  if (space == std::string::npos || space == 0 || space + 1 == key.size())
    fail(at, fmt::format("corrupted: message '{}': key '{}' is not 'type name'", static_cast<char>(type), printable(key)));
  const std::string vtype = key.substr(0, space), name = key.substr(space + 1);
  std::optional<double> number;
  std::string value;
  if (const TypeInfo* ti = find_type(vtype)) {
    if (value_bytes != ti->bytes)
      fail(at, fmt::format("corrupted: '{}' holds {} bytes for a {}", printable(name), value_bytes, vtype));
    number = decode(ti->type, b_.data() + value_at);
    value = fmt::format("{}", *number);
  } else if (vtype.starts_with("char[")) {
    value = text(value_at, value_bytes);
  } else {
    value = fmt::format("<{} bytes of {}>", value_bytes, printable(vtype));
  }
  if (!opt_.keep_info) return;
  if (type == 'I') {
    log_.info[name] = value;
  } else if (type == 'M') {
    std::string& v = log_.info[name];
    v += continued || v.empty() ? value : "\n" + value;
  } else if (type == 'P' && !in_data_) {
    if (!number) fail(at, fmt::format("corrupted: parameter '{}' of type '{}'", printable(name), printable(vtype)));
    log_.parameters[name] = *number;
  }
}

void Parser::flatten(const std::string& type, const std::string& prefix, int depth, std::size_t at, UlogTopic& topic,
                     std::size_t& offset) {
  if (depth > max_nesting) fail(at, fmt::format("corrupted: format '{}' nests deeper than {} (a cycle?)", printable(type), max_nesting));
  const auto f = formats_.find(type);
  if (f == formats_.end()) fail(at, fmt::format("corrupted: format '{}' is not defined", printable(type)));
  if (depth > 0 && f->second.empty()) fail(at, fmt::format("corrupted: nested format '{}' has no fields", printable(type)));
  for (const FormatField& field : f->second) {
    const std::size_t count = std::max<std::size_t>(field.array_size, 1);
    const TypeInfo* scalar = find_type(field.type);
    for (std::size_t i = 0; i < count; ++i) {
      const std::string name = prefix + field.name + (field.array_size ? fmt::format("[{}]", i) : "");
      if (scalar) {
        if (offset + scalar->bytes > max_row_bytes)
          fail(at, fmt::format("corrupted: topic '{}' is larger than a data message can hold", printable(topic.name)));
        if (++fields_total_ > max_fields_total) fail(at, "corrupted: more fields than any log holds (over 2^20)");
        topic.fields.push_back({name, scalar->type, offset});
        offset += scalar->bytes;
      } else {
        flatten(field.type, name + ".", depth + 1, at, topic, offset);
      }
    }
  }
}

void Parser::add_logged(std::size_t at, std::size_t body, std::size_t size) {
  if (size < 4) fail(at, fmt::format("corrupted: add-logged message of {} bytes", size));
  UlogTopic t;
  t.multi_id = b_[body];
  t.msg_id = static_cast<std::uint16_t>(le(b_.data() + body + 1, 2));
  t.name = text(body + 3, size - 3);
  std::size_t full = 0;
  flatten(t.name, "", 0, at, t, full);
  // Padding at the end is not logged (pyulog drops it too).
  while (!t.fields.empty() && t.fields.back().name.starts_with("_padding")) t.fields.pop_back();
  t.row_bytes = t.fields.empty() ? 0 : t.fields.back().offset + type_bytes(t.fields.back().type);
  std::erase_if(t.fields, [](const UlogField& f) { return f.name.starts_with("_padding"); });
  const std::size_t ts = t.field_index("timestamp");
  if (ts == static_cast<std::size_t>(-1) || t.fields[ts].type != UlogType::uint64)
    fail(at, fmt::format("corrupted: topic '{}' has no uint64_t timestamp field", printable(t.name)));
  t.timestamp_offset = t.fields[ts].offset;
  // The same topic and instance again (after a remove, or in appended
  // data): one topic, its rows continued.
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].name == t.name && topics_[i].multi_id == t.multi_id) {
      if (topics_[i].row_bytes != t.row_bytes)
        fail(at, fmt::format("corrupted: topic '{}' instance {} subscribed again with another format", printable(t.name), t.multi_id));
      subscribed_[t.msg_id] = i;
      return;
    }
  if (const auto s = subscribed_.find(t.msg_id); s != subscribed_.end())
    fail(at, fmt::format("corrupted: msg_id {} subscribed twice ('{}' and '{}')", t.msg_id, printable(topics_[s->second].name), printable(t.name)));
  subscribed_[t.msg_id] = topics_.size();
  keep_.push_back(opt_.topics.empty() || std::find(opt_.topics.begin(), opt_.topics.end(), t.name) != opt_.topics.end());
  full_bytes_.push_back(full);
  data_seen_.push_back(false);
  topics_.push_back(std::move(t));
}

void Parser::data(std::size_t at, std::size_t body, std::size_t size) {
  if (size < 2) fail(at, fmt::format("corrupted: data message of {} bytes", size));
  const std::uint16_t msg_id = static_cast<std::uint16_t>(le(b_.data() + body, 2));
  const auto s = subscribed_.find(msg_id);
  if (s == subscribed_.end()) fail(at, fmt::format("corrupted: data message for msg_id {}, which no topic is subscribed as", msg_id));
  UlogTopic& t = topics_[s->second];
  const std::size_t payload = size - 2;
  if (payload < t.row_bytes || payload > full_bytes_[s->second])
    fail(at, fmt::format("corrupted: data message of {} bytes for topic '{}' instance {}, whose format has {}",
                         payload, printable(t.name), t.multi_id, t.row_bytes));
  const std::uint8_t* row = b_.data() + body + 2;
  const std::uint64_t ts = le(row + t.timestamp_offset, 8);
  if (ts > last_timestamp_us_) last_timestamp_us_ = ts;
  data_seen_[s->second] = true;
  if (keep_[s->second]) t.rows.insert(t.rows.end(), row, row + t.row_bytes);
}

// The names of the topics with data, read or not, at most 30.
std::string topic_list(const UlogLog& log) {
  std::vector<std::string> names = log.unread_topics;
  for (const UlogTopic& t : log.topics) names.push_back(t.name);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i == 30) return out + fmt::format(", ... ({} in all)", names.size());
    out += (out.empty() ? "" : ", ") + names[i];
  }
  return out;
}

}  // namespace

const char* type_name(UlogType type) noexcept {
  for (const TypeInfo& t : types)
    if (t.type == type) return t.name.data();
  return "?";
}

std::size_t type_size(UlogType type) noexcept { return type_bytes(type); }

std::size_t UlogTopic::field_index(std::string_view field) const noexcept {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == field) return i;
  return static_cast<std::size_t>(-1);
}

double UlogTopic::value(std::size_t field, std::size_t row) const noexcept {
  return decode(fields[field].type, rows.data() + row * row_bytes + fields[field].offset);
}

std::uint64_t UlogTopic::raw(std::size_t field, std::size_t row) const noexcept {
  return le(rows.data() + row * row_bytes + fields[field].offset, type_bytes(fields[field].type));
}

std::uint64_t UlogTopic::timestamp_us(std::size_t row) const noexcept {
  return le(rows.data() + row * row_bytes + timestamp_offset, 8);
}

const UlogTopic& UlogLog::topic(std::string_view name, unsigned multi_id) const {
  std::string instances;
  for (const UlogTopic& t : topics)
    if (t.name == name) {
      if (t.multi_id == multi_id) return t;
      instances += fmt::format("{}{}", instances.empty() ? "" : ", ", t.multi_id);
    }
  if (!instances.empty())
    throw DataError(fmt::format("{}: topic '{}' has no instance {} (instances with data: {})", path, name, multi_id, instances));
  throw DataError(fmt::format("{}: no topic '{}' with data (topics: {})", path, printable(name), topic_list(*this)));
}

bool is_ulog_file(const std::string& path) {
  // A pipe or FIFO is read once, by the reader it is meant for: not sniffed.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  char head[7] = {};
  if (!in.read(head, 7)) return false;
  return std::memcmp(head, magic, 7) == 0;
}

namespace {

// A file mapped read-only, parsed in place: no copy into a buffer, no
// zero-filled buffer first (more than half of reading a 500 MB log; a
// file truncated while it is read would fault, as with any mapping).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (p != MAP_FAILED) {
        data_ = p;
        size_ = static_cast<std::size_t>(st.st_size);
        ::madvise(data_, size_, MADV_SEQUENTIAL);
      }
    }
    ::close(fd);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_) ::munmap(data_, size_);
  }
  bool mapped() const noexcept { return data_ != nullptr; }
  std::span<const std::uint8_t> bytes() const noexcept { return {static_cast<const std::uint8_t*>(data_), size_}; }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

UlogLog read_ulog(const std::string& path, const UlogOptions& options) {
  if (const MappedFile file(path); file.mapped()) return parse_ulog(file.bytes(), path, options);
  // Not a regular file that maps (a pipe, an empty file): read as a stream.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot open", shown_path(path)));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw DataError(fmt::format("{}: read error", shown_path(path)));
  return parse_ulog(bytes, path, options);
}

UlogLog parse_ulog(std::span<const std::uint8_t> bytes, const std::string& path, const UlogOptions& options) {
  return Parser(bytes, path, options).run();
}

bool parse_topic_spec(std::string_view text, std::string& name, unsigned& multi_id) {
  const std::size_t colon = text.rfind(':');
  std::string_view n = text.substr(0, colon);
  multi_id = 0;
  if (colon != std::string_view::npos) {
    const std::string_view id = text.substr(colon + 1);
    auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), multi_id);
    if (id.empty() || ec != std::errc{} || end != id.data() + id.size() || multi_id > 255) return false;
  }
  if (n.empty()) return false;
  name = std::string(n);
  return true;
}

ColumnTable topic_columns(const UlogLog& log, const UlogTopic& topic, const std::vector<std::string>& fields) {
  ColumnTable t;
  std::vector<std::size_t> index;
  if (fields.empty()) {
    for (std::size_t i = 0; i < topic.fields.size(); ++i) index.push_back(i);
  } else {
    for (const std::string& f : fields) {
      const std::size_t i = topic.field_index(f);
      if (i == static_cast<std::size_t>(-1)) {
        std::string known;
        for (const UlogField& u : topic.fields) known += fmt::format("{}{}", known.empty() ? "" : ", ", u.name);
        throw DataError(fmt::format("{}: topic '{}' instance {} has no field '{}' (fields: {})", log.path, topic.name,
                                    topic.multi_id, printable(f), known));
      }
      index.push_back(i);
    }
  }
  const std::size_t rows = topic.row_count();
  if (rows == 0) throw DataError(fmt::format("{}: topic '{}' instance {} has no data", log.path, topic.name, topic.multi_id));
  for (std::size_t i : index) {
    t.names.push_back(topic.fields[i].name);
    std::vector<double> v(rows);
    for (std::size_t r = 0; r < rows; ++r) v[r] = topic.value(i, r);
    t.values.push_back(std::move(v));
  }
  t.line_numbers.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) t.line_numbers[r] = r + 1;  // the row, 1-based: a ULog has no lines
  return t;
}

std::vector<std::pair<std::string, double>> constant_fields(const UlogTopic& topic) {
  std::vector<std::pair<std::string, double>> out;
  const std::size_t rows = topic.row_count();
  if (rows == 0) return out;
  for (std::size_t i = 0; i < topic.fields.size(); ++i) {
    const UlogField& f = topic.fields[i];
    const std::size_t n = type_bytes(f.type);
    const std::uint8_t* first = topic.rows.data() + f.offset;
    bool same = true;
    for (std::size_t r = 1; r < rows && same; ++r) same = std::memcmp(first, first + r * topic.row_bytes, n) == 0;
    if (same) out.emplace_back(f.name, topic.value(i, 0));
  }
  return out;
}

}  // namespace resotherm::io
