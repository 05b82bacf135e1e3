#pragma once
/// The MCAP library's little-endian encoding and its bounded decoding cursor (internal to
/// services/mcap). Every read is checked against the bytes left; a failure names the file, the
/// absolute byte offset, the record and field, and what was expected.

#include "services/common/error.hpp"
#include "services/mcap/mcap.hpp"

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace swarmtwin::mcap::detail {

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void PutInt(Bytes& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(value) >> (8 * i)));
  }
}
inline void PutBytes(Bytes& out, std::span<const std::uint8_t> bytes) {
  out.insert(out.end(), bytes.begin(), bytes.end());
}
inline void PutString(Bytes& out, std::string_view s) {
  PutInt<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
void PutKeyValues(Bytes& out, const KeyValues& values);
/// A record's opcode and u64 content length, then the content.
void PutRecord(Bytes& out, Opcode opcode, std::span<const std::uint8_t> content);

/// Reads fields from `bytes`, whose first byte is at absolute offset `base` of `file` (for a
/// chunk's decompressed records: the chunk's offset, and `in` says "in the chunk at ...").
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> bytes, std::uint64_t base, const std::string& file,
         std::string in = {})
      : bytes_(bytes), base_(base), file_(file), in_(std::move(in)) {}

  template <typename T>
  T Int(const char* field) {
    Need(sizeof(T), field);
    T value = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      value = static_cast<T>(value | (static_cast<T>(bytes_[pos_ + i]) << (8 * i)));
    }
    pos_ += sizeof(T);
    return value;
  }
  std::string String(const char* field) {
    const auto n = Int<std::uint32_t>(field);
    Need(n, field);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  /// `n` bytes as a view into the input.
  std::span<const std::uint8_t> Take(std::uint64_t n, const char* field) {
    Need(n, field);
    auto view = bytes_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return view;
  }
  /// A u32 byte length, then that many bytes.
  std::span<const std::uint8_t> Bytes32(const char* field) { return Take(Int<std::uint32_t>(field), field); }
  KeyValues KeyValueMap(const char* field);

  std::size_t pos() const { return pos_; }
  std::size_t left() const { return bytes_.size() - pos_; }
  std::uint64_t offset() const { return base_ + pos_; }  ///< absolute offset of the next byte
  /// Throws Error(kInvalidArgument): "FILE: offset N[ in ...]: what".
  [[noreturn]] void Fail(const std::string& what) const { FailAt(offset(), what); }
  [[noreturn]] void FailAt(std::uint64_t offset, const std::string& what) const;

 private:
  void Need(std::uint64_t n, const char* field) {
    if (n > left()) {
      Fail(std::string(field) + ": needs " + std::to_string(n) + " bytes, " + std::to_string(left()) +
           " left");
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_{0};
  std::uint64_t base_{0};
  const std::string& file_;
  std::string in_;
};

}  // namespace swarmtwin::mcap::detail
