// Bounded little-endian reading and writing for lipcart's binary model file, and the
// whole-file reads and atomic writes around it. Values are assembled byte by byte, so the
// bytes on disk never depend on the host's endianness or struct layout, and a reader can never
// step outside the buffer it was given.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include "lipcart/status.h"

namespace lipcart {

// For loops that take the same path whatever the bytes (checksums): coverage tracing of their
// per-byte compare tells a fuzzer nothing, and in the model fuzzer it took half the time.
#if defined(__clang__)
#define LIPCART_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define LIPCART_NO_COVERAGE
#endif

inline constexpr uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;
inline constexpr uint64_t kFnv1a64Prime = 0x100000001b3ULL;

// 64-bit FNV-1a. Every single-byte change of the input changes the result, because each
// step is a bijection of the running hash.
LIPCART_NO_COVERAGE uint64_t Fnv1a64(std::string_view bytes, uint64_t hash = kFnv1a64Offset);

// Little-endian decoding of a buffer known to hold at least 4 or 8 bytes.
uint32_t LoadLe32(const char* p);
uint64_t LoadLe64(const char* p);

// Appends little-endian values to a growing byte string.
class ByteWriter {
 public:
  void U8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v);
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void U64(uint64_t v);
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v);  // IEEE-754 bit pattern, so NaN payloads and -0.0 survive
  void Bytes(std::string_view bytes) { out_.append(bytes); }
  void String(std::string_view s);  // u32 byte length, then the bytes

  size_t size() const { return out_.size(); }
  const std::string& bytes() const { return out_; }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads little-endian values from a slice of a larger buffer. Every read checks the bytes
// left first and, when too few remain, returns false and consumes nothing.
class ByteReader {
 public:
  // `bytes` starts at absolute offset `base` of the buffer it was cut from (for messages).
  explicit ByteReader(std::string_view bytes, uint64_t base = 0) : bytes_(bytes), base_(base) {}

  uint64_t offset() const { return base_ + pos_; }  // absolute offset of the next byte
  uint64_t remaining() const { return bytes_.size() - pos_; }

  bool U8(uint8_t* v);
  bool U32(uint32_t* v);
  bool I32(int32_t* v);
  bool U64(uint64_t* v);
  bool I64(int64_t* v);
  bool F64(double* v);
  bool Bytes(uint64_t n, std::string_view* out);

 private:
  std::string_view bytes_;
  uint64_t base_ = 0;
  size_t pos_ = 0;
};

// A ByteReader whose failures are Status values naming the source, the place (e.g. "section
// TREE"), an optional context (e.g. "tree 3 'ae'") and the field:
//   DataLoss   "m.lcm: truncated in section TREE (tree 3 'ae'): name needs 9 bytes at ..."
//   Invalid    "m.lcm: section TREE (tree 3 'ae'): node count 7 exceeds the limit 5"
class FieldReader {
 public:
  FieldReader(std::string_view source, std::string where, std::string_view bytes, uint64_t base,
              uint32_t max_string_bytes)
      : source_(source),
        where_(std::move(where)),
        r_(bytes, base),
        max_string_bytes_(max_string_bytes) {}

  void set_context(std::string context) { context_ = std::move(context); }
  uint64_t remaining() const { return r_.remaining(); }

  Status U8(const char* field, uint8_t* v);
  Status U32(const char* field, uint32_t* v);
  Status I32(const char* field, int32_t* v);
  Status Int(const char* field, int* v);  // stored as i32
  Status U64(const char* field, uint64_t* v);
  Status I64(const char* field, int64_t* v);
  Status F64(const char* field, double* v);
  Status Bool(const char* field, bool* v);  // one byte, 0 or 1
  Status String(const char* field, std::string* s);
  Status Bytes(const char* field, uint64_t n, std::string_view* v);
  // One byte holding an enum with a uint8_t underlying type, refused above `max`.
  template <typename E>
  Status Enum(const char* field, E max, E* v) {
    uint8_t b = 0;
    LIPCART_RETURN_IF_ERROR(U8(field, &b));
    if (b > static_cast<uint8_t>(max)) return EnumOutOfRange(field, b, static_cast<uint8_t>(max));
    *v = static_cast<E>(b);
    return Status::Ok();
  }
  // A u32 count, refused above `limit` or when `n` items of at least `min_bytes_each` could
  // not fit in the bytes left, so a hostile count never drives an allocation.
  Status Count(const char* field, uint32_t limit, uint64_t min_bytes_each, uint32_t* n);
  // A u32 count that must equal `expected` (`why` explains it), then that many doubles.
  Status Doubles(const char* field, uint64_t expected, const std::string& why, double* out);
  // DataLoss unless `bytes` more bytes are left.
  Status Ensure(const std::string& field, uint64_t bytes) const;
  // InvalidArgument unless every byte was consumed.
  Status Finish() const;

  Status Invalid(const std::string& message) const;

 private:
  std::string Where() const;
  Status EnumOutOfRange(const char* field, uint8_t value, uint8_t max) const;
  Status Short(const std::string& field, uint64_t need) const;

  std::string source_;
  std::string where_;
  ByteReader r_;
  uint32_t max_string_bytes_;
  std::string context_;
};

// The whole file, or IoError naming the path; ResourceExhausted beyond `max_bytes`.
Result<std::string> ReadFileBytes(const std::filesystem::path& path, uint64_t max_bytes);

// Writes a temporary file next to `path`, syncs it and renames it over `path`, so readers see
// the old file or the complete new one, never a partial write. IoError names the path.
Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace lipcart
