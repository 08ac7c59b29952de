// A small generic writer of PX4 ULog files (.ulg), written from the public format specification
// ("ULog File Format", docs.px4.io, dev_log/ulog_file_format), the counterpart of ulog_reader.h.
//
// A file is built in memory in the order the specification requires: the 16-byte header (magic
// "ULog" 01 12 35, version 1, start timestamp in microseconds), the flag bits message 'B' (all
// flags clear: no appended data), the definitions section (formats 'F', info 'I', parameters 'P'),
// then the data section (subscriptions 'A', data 'D', logged strings 'L'). Formats are given as
// field lists and laid out packed in the given order; a field whose name starts with `_padding` is
// written as zeros, and a trailing padding field is left out of data messages, as PX4's logger does.
// Values are written little endian. Nested formats are not supported (none is needed here).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/ulog/ulog_reader.h"

namespace aerosens {

// One field of a format to write: a base type name as the ULog specification spells it
// ("uint64_t", "float", "bool", ...), a name and an array length (0 for a scalar).
struct UlogWriterField {
  std::string type;
  std::string name;
  std::size_t array_size = 0;
};

// The packed layout of a format: every field's offset, the total size and the trailing padding.
struct UlogWriterFormat {
  std::string name;
  std::vector<UlogWriterField> fields;
  std::vector<std::size_t> offsets;  // bytes from the start of the message, one per field
  std::size_t size = 0;              // bytes, padding included
  std::size_t trailing_padding = 0;  // bytes of a last `_padding` field (not written in data)
  // "name:type field;type[n] field;..." as in the format message.
  std::string Definition() const;
  // Index of a field; std::logic_error when there is none (a programming error).
  std::size_t FieldIndex(std::string_view field) const;
};

// Lays out `fields` packed in the given order. std::logic_error for an unknown type name.
UlogWriterFormat MakeUlogWriterFormat(std::string name, std::vector<UlogWriterField> fields);

// One data message of a format being filled: every field starts at zero.
class UlogRecord {
 public:
  explicit UlogRecord(const UlogWriterFormat& format);
  // Sets element `index` of a numeric field, converting to the field's type (integers are rounded
  // to nearest and saturated; bool is value != 0). std::logic_error for an unknown field or index.
  UlogRecord& Set(std::string_view field, double value, std::size_t index = 0);
  // Integer fields that a double cannot hold exactly (timestamps).
  UlogRecord& SetU64(std::string_view field, std::uint64_t value);
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  const UlogWriterFormat& format() const { return *format_; }

 private:
  const UlogWriterFormat* format_;
  std::vector<std::uint8_t> bytes_;
};

class UlogFileWriter {
 public:
  // `start_us`: the header timestamp (microseconds of the flight controller's clock when logging
  // started).
  explicit UlogFileWriter(std::uint64_t start_us);

  // Definitions section (before the first AddLogged).
  void AddFormat(const UlogWriterFormat& format);
  void AddInfo(std::string_view key, std::string_view text);   // char[n]
  void AddInfo(std::string_view key, std::int32_t value);      // int32_t
  void AddInfoU32(std::string_view key, std::uint32_t value);  // uint32_t
  void AddParameter(std::string_view name, std::int32_t value);
  void AddParameter(std::string_view name, float value);

  // Data section. AddLogged subscribes to a format added before (by name) and returns the message
  // id of its data messages.
  std::uint16_t AddLogged(std::string_view format_name, std::uint8_t multi_id = 0);
  // A data message: the record's bytes without its trailing padding. The record must be of the
  // subscribed format.
  void AddData(std::uint16_t msg_id, const UlogRecord& record);
  // A logged string ('L'): log_level '0' (emergency) .. '7' (debug).
  void AddLoggedString(char log_level, std::uint64_t timestamp_us, std::string_view text);

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Writes the file atomically (core/common/atomic_file.h).
  void WriteFile(const std::filesystem::path& path) const;

 private:
  void Message(char type, const std::vector<std::uint8_t>& payload);
  std::vector<std::uint8_t> bytes_;
  std::map<std::string, UlogWriterFormat, std::less<>> formats_;
  std::vector<const UlogWriterFormat*> subscriptions_;  // by message id
  bool data_section_ = false;
};

}  // namespace aerosens
