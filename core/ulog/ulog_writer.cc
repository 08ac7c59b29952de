#include "core/ulog/ulog_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/atomic_file.h"

namespace aerosens {
namespace {

void PutLe(std::vector<std::uint8_t>* out, std::size_t at, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) (*out)[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void AppendLe(std::vector<std::uint8_t>* out, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void AppendText(std::vector<std::uint8_t>* out, std::string_view text) {
  out->insert(out->end(), text.begin(), text.end());
}

template <typename I>
std::uint64_t SaturatedInteger(double value) {
  const double r = std::nearbyint(value);
  I v;
  if (!(r == r)) {
    v = 0;
  } else if (r <= static_cast<double>(std::numeric_limits<I>::min())) {
    v = std::numeric_limits<I>::min();
  } else if (r >= static_cast<double>(std::numeric_limits<I>::max())) {
    v = std::numeric_limits<I>::max();
  } else {
    v = static_cast<I>(r);
  }
  return static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<I>>(v));
}

}  // namespace

std::string UlogWriterFormat::Definition() const {
  std::string d = name + ":";
  for (const UlogWriterField& f : fields) {
    d += f.type;
    if (f.array_size > 0) d += "[" + std::to_string(f.array_size) + "]";
    d += " " + f.name + ";";
  }
  return d;
}

std::size_t UlogWriterFormat::FieldIndex(std::string_view field) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == field) return i;
  }
  throw std::logic_error("ULog writer: format '" + name + "' has no field '" + std::string(field) +
                         "'");
}

UlogWriterFormat MakeUlogWriterFormat(std::string name, std::vector<UlogWriterField> fields) {
  UlogWriterFormat f;
  f.name = std::move(name);
  f.fields = std::move(fields);
  for (const UlogWriterField& field : f.fields) {
    const UlogType type = UlogTypeFromName(field.type);
    if (type == UlogType::kNested)
      throw std::logic_error("ULog writer: unsupported type '" + field.type + "'");
    f.offsets.push_back(f.size);
    f.size += UlogTypeSize(type) * std::max<std::size_t>(field.array_size, 1);
  }
  if (!f.fields.empty() && f.fields.back().name.rfind("_padding", 0) == 0)
    f.trailing_padding = f.size - f.offsets.back();
  return f;
}

UlogRecord::UlogRecord(const UlogWriterFormat& format) : format_(&format), bytes_(format.size, 0) {}

UlogRecord& UlogRecord::Set(std::string_view field, double value, std::size_t index) {
  const std::size_t i = format_->FieldIndex(field);
  const UlogWriterField& f = format_->fields[i];
  if (index >= std::max<std::size_t>(f.array_size, 1)) {
    throw std::logic_error("ULog writer: index " + std::to_string(index) + " out of " +
                           format_->name + "." + f.name);
  }
  const UlogType type = UlogTypeFromName(f.type);
  const std::size_t size = UlogTypeSize(type);
  const std::size_t at = format_->offsets[i] + index * size;
  std::uint64_t raw = 0;
  switch (type) {
    case UlogType::kFloat:
      raw = std::bit_cast<std::uint32_t>(static_cast<float>(value));
      break;
    case UlogType::kDouble:
      raw = std::bit_cast<std::uint64_t>(value);
      break;
    case UlogType::kBool:
      raw = value != 0.0 ? 1 : 0;
      break;
    case UlogType::kInt8:
      raw = SaturatedInteger<std::int8_t>(value);
      break;
    case UlogType::kUInt8:
    case UlogType::kChar:
      raw = SaturatedInteger<std::uint8_t>(value);
      break;
    case UlogType::kInt16:
      raw = SaturatedInteger<std::int16_t>(value);
      break;
    case UlogType::kUInt16:
      raw = SaturatedInteger<std::uint16_t>(value);
      break;
    case UlogType::kInt32:
      raw = SaturatedInteger<std::int32_t>(value);
      break;
    case UlogType::kUInt32:
      raw = SaturatedInteger<std::uint32_t>(value);
      break;
    case UlogType::kInt64:
      raw = SaturatedInteger<std::int64_t>(value);
      break;
    case UlogType::kUInt64:
      raw = SaturatedInteger<std::uint64_t>(value);
      break;
    case UlogType::kNested:
      break;
  }
  PutLe(&bytes_, at, raw, size);
  return *this;
}

UlogRecord& UlogRecord::SetU64(std::string_view field, std::uint64_t value) {
  const std::size_t i = format_->FieldIndex(field);
  if (format_->fields[i].type != "uint64_t")
    throw std::logic_error("ULog writer: " + format_->name + "." + std::string(field) +
                           " is not uint64_t");
  PutLe(&bytes_, format_->offsets[i], value, 8);
  return *this;
}

UlogFileWriter::UlogFileWriter(std::uint64_t start_us) {
  for (std::uint8_t b : {0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35}) bytes_.push_back(b);
  bytes_.push_back(1);  // file format version
  AppendLe(&bytes_, start_us, 8);
  // Flag bits: compat[8], incompat[8], appended_offsets[3], all zero.
  Message('B', std::vector<std::uint8_t>(8 + 8 + 3 * 8, 0));
}

void UlogFileWriter::Message(char type, const std::vector<std::uint8_t>& payload) {
  if (payload.size() > 0xFFFF) throw std::logic_error("ULog writer: message too long");
  AppendLe(&bytes_, payload.size(), 2);
  bytes_.push_back(static_cast<std::uint8_t>(type));
  bytes_.insert(bytes_.end(), payload.begin(), payload.end());
}

void UlogFileWriter::AddFormat(const UlogWriterFormat& format) {
  if (data_section_) throw std::logic_error("ULog writer: format after the data section began");
  formats_[format.name] = format;
  std::vector<std::uint8_t> p;
  AppendText(&p, format.Definition());
  Message('F', p);
}

void UlogFileWriter::AddInfo(std::string_view key, std::string_view text) {
  std::vector<std::uint8_t> p;
  const std::string k = "char[" + std::to_string(text.size()) + "] " + std::string(key);
  p.push_back(static_cast<std::uint8_t>(k.size()));
  AppendText(&p, k);
  AppendText(&p, text);
  Message('I', p);
}

void UlogFileWriter::AddInfo(std::string_view key, std::int32_t value) {
  std::vector<std::uint8_t> p;
  const std::string k = "int32_t " + std::string(key);
  p.push_back(static_cast<std::uint8_t>(k.size()));
  AppendText(&p, k);
  AppendLe(&p, static_cast<std::uint32_t>(value), 4);
  Message('I', p);
}

void UlogFileWriter::AddInfoU32(std::string_view key, std::uint32_t value) {
  std::vector<std::uint8_t> p;
  const std::string k = "uint32_t " + std::string(key);
  p.push_back(static_cast<std::uint8_t>(k.size()));
  AppendText(&p, k);
  AppendLe(&p, value, 4);
  Message('I', p);
}

void UlogFileWriter::AddParameter(std::string_view name, std::int32_t value) {
  std::vector<std::uint8_t> p;
  const std::string k = "int32_t " + std::string(name);
  p.push_back(static_cast<std::uint8_t>(k.size()));
  AppendText(&p, k);
  AppendLe(&p, static_cast<std::uint32_t>(value), 4);
  Message('P', p);
}

void UlogFileWriter::AddParameter(std::string_view name, float value) {
  std::vector<std::uint8_t> p;
  const std::string k = "float " + std::string(name);
  p.push_back(static_cast<std::uint8_t>(k.size()));
  AppendText(&p, k);
  AppendLe(&p, std::bit_cast<std::uint32_t>(value), 4);
  Message('P', p);
}

std::uint16_t UlogFileWriter::AddLogged(std::string_view format_name, std::uint8_t multi_id) {
  const auto it = formats_.find(format_name);
  if (it == formats_.end())
    throw std::logic_error("ULog writer: subscription to undefined format " +
                           std::string(format_name));
  data_section_ = true;
  const auto id = static_cast<std::uint16_t>(subscriptions_.size());
  subscriptions_.push_back(&it->second);
  std::vector<std::uint8_t> p;
  p.push_back(multi_id);
  AppendLe(&p, id, 2);
  AppendText(&p, format_name);
  Message('A', p);
  return id;
}

void UlogFileWriter::AddData(std::uint16_t msg_id, const UlogRecord& record) {
  if (msg_id >= subscriptions_.size() || subscriptions_[msg_id]->name != record.format().name)
    throw std::logic_error("ULog writer: data of '" + record.format().name +
                           "' under a wrong message id");
  const UlogWriterFormat& f = *subscriptions_[msg_id];
  std::vector<std::uint8_t> p;
  p.reserve(2 + f.size);
  AppendLe(&p, msg_id, 2);
  p.insert(p.end(), record.bytes().begin(),
           record.bytes().end() - static_cast<std::ptrdiff_t>(f.trailing_padding));
  Message('D', p);
}

void UlogFileWriter::AddLoggedString(char log_level, std::uint64_t timestamp_us,
                                     std::string_view text) {
  std::vector<std::uint8_t> p;
  p.push_back(static_cast<std::uint8_t>(log_level));
  AppendLe(&p, timestamp_us, 8);
  AppendText(&p, text);
  Message('L', p);
}

void UlogFileWriter::WriteFile(const std::filesystem::path& path) const {
  WriteFileAtomically(path, std::string(bytes_.begin(), bytes_.end()));
}

}  // namespace aerosens
