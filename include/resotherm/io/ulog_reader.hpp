#pragma once
// Reader of PX4's ULog files, as PX4's "ULog File Format" document specifies
// them (file version 1, little endian): the 16-byte header (magic
// "ULog" 0x01 0x12 0x35, version, start timestamp µs), the definitions
// section (flag bits 'B', formats 'F', info 'I' and 'M', parameters 'P' and
// 'Q') and the data section (add_logged 'A', remove 'R', data 'D', logging
// 'L', tagged logging 'C', dropout 'O', sync 'S', and 'I', 'M', 'P', 'Q'
// again). Appended data (incompat flag bit 0) is read as PX4 writes it: the
// data section up to each appended offset, then from that offset on.
//
// Topics are flattened as pyulog flattens them (nested formats as `a.b`,
// arrays as `name[i]`, an array of nested types as `a[i].b`), padding at the
// end of a format dropped, and `_padding*` fields left out of the columns,
// as pyulog's ulog2csv leaves them out. Values are read as doubles (char and
// bool as pyulog's int8; a 64-bit integer beyond 2^53 rounds).
//
// The reader is strict where pyulog is lenient: a message cut short, a data
// message whose size is not its format's, a data message for a msg_id with
// no subscription, a format that names an unknown type, or bytes that are
// not a message are a DataError "FILE: byte OFFSET: what", never undefined
// behaviour (fuzz/ulog_reader_fuzz.cpp). Unknown message types are skipped,
// as the specification asks, so newer loggers stay readable.
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "resotherm/io/column_table.hpp"

namespace resotherm::io {

// The ULog scalar types.
enum class UlogType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, boolean, character };

// "float", "uint64_t", ...: the type as a format message spells it.
const char* type_name(UlogType type) noexcept;
// Its size in bytes.
std::size_t type_size(UlogType type) noexcept;

// One flattened field of a topic.
struct UlogField {
  std::string name;         // pyulog's name: x, gyro_rad[0], a.b
  UlogType type{};
  std::size_t offset = 0;   // byte offset in a data message's payload (after msg_id)
};

// One subscription (topic and multi-instance id) and its data messages.
struct UlogTopic {
  std::string name;             // the format's name: sensor_gyro
  std::uint8_t multi_id = 0;    // the instance
  std::uint16_t msg_id = 0;
  std::vector<UlogField> fields;  // without `_padding*`; `timestamp` among them
  std::size_t row_bytes = 0;      // payload of one data message, without trailing padding
  std::size_t timestamp_offset = 0;
  std::vector<std::uint8_t> rows;  // row_bytes per data message, in file order

  std::size_t row_count() const noexcept { return row_bytes ? rows.size() / row_bytes : 0; }
  // Index of a field by name; npos if absent.
  std::size_t field_index(std::string_view field) const noexcept;
  double value(std::size_t field, std::size_t row) const noexcept;
  // The field's bytes as a little-endian unsigned integer (exact 64-bit
  // values; a signed type's sign is the caller's to extend).
  std::uint64_t raw(std::size_t field, std::size_t row) const noexcept;
  std::uint64_t timestamp_us(std::size_t row) const noexcept;
};

// A logged string ('L', or 'C' with its tag).
struct UlogMessage {
  std::uint8_t level = 0;  // '0' emergency ... '7' debug (ASCII digits, as PX4 writes them)
  bool tagged = false;
  std::uint16_t tag = 0;
  std::uint64_t timestamp_us = 0;
  std::string text;
};

// A dropout ('O'): `duration_ms` of data lost after the last data timestamp.
struct UlogDropout {
  std::uint64_t timestamp_us = 0;
  std::uint16_t duration_ms = 0;
};

struct UlogOptions {
  // Only these topics' data are kept (the others' data messages are
  // checked and skipped); empty: every topic.
  std::vector<std::string> topics{};
  // Info ('I', 'M') and parameter ('P', 'Q') values kept, or skipped.
  bool keep_info = true;
  // Logged strings ('L', 'C') and dropouts kept, or skipped.
  bool keep_messages = true;
};

struct UlogLog {
  std::string path;
  std::uint8_t version = 0;
  std::uint64_t start_timestamp_us = 0;
  std::array<std::uint8_t, 8> compat_flags{}, incompat_flags{};
  std::vector<std::uint64_t> appended_offsets;  // non-zero offsets of the flag bits
  std::vector<UlogTopic> topics;                // sorted by name, then instance (as pyulog)
  std::vector<std::string> unread_topics;       // names of topics with data that UlogOptions::topics left out
  std::map<std::string, std::string> info;      // key -> value as text ('I'; 'M' values joined)
  std::map<std::string, double> parameters;     // initial values ('P' in the definitions)
  std::vector<UlogMessage> messages;
  std::vector<UlogDropout> dropouts;
  std::size_t syncs = 0;

  // The topic `name` instance `multi_id`; a DataError naming the file and
  // listing what there is when absent.
  const UlogTopic& topic(std::string_view name, unsigned multi_id = 0) const;
};

// True when the file starts with the ULog magic (a missing or short file: false).
// (A regular file only: a pipe is never sniffed, it is read once by its reader.)
bool is_ulog_file(const std::string& path);

// Reads a whole file. A DataError when it is not a ULog, is cut short or
// corrupted, or holds no data message.
UlogLog read_ulog(const std::string& path, const UlogOptions& options = {});
// The same from bytes in memory (messages name `path`).
UlogLog parse_ulog(std::span<const std::uint8_t> bytes, const std::string& path, const UlogOptions& options = {});

// "sensor_gyro" or "sensor_gyro:1": a topic and instance (0 when not given);
// a DataError-free parse: false for text that is not NAME[:N], N 0..255.
bool parse_topic_spec(std::string_view text, std::string& name, unsigned& multi_id);

// The topic's fields as columns (all when `fields` is empty), a DataError
// naming the file and topic for a field it does not have or a topic
// without data.
ColumnTable topic_columns(const UlogLog& log, const UlogTopic& topic, const std::vector<std::string>& fields = {});

// The fields whose value never changes over the topic's rows, with that
// value (device_id of a sensor topic): what a calibration's provenance can
// record. Empty for a topic without rows.
std::vector<std::pair<std::string, double>> constant_fields(const UlogTopic& topic);

}  // namespace resotherm::io
