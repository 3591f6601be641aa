#include "byte_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace lipcart {
namespace {

std::string Num(uint64_t v) { return std::to_string(v); }

std::string ErrnoText(int err) { return std::strerror(err); }

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

LIPCART_NO_COVERAGE uint64_t Fnv1a64(std::string_view bytes, uint64_t hash) {
  for (const char c : bytes) {
    hash ^= static_cast<uint8_t>(c);
    hash *= kFnv1a64Prime;
  }
  return hash;
}

uint32_t LoadLe32(const char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(p[i]);
  return v;
}

uint64_t LoadLe64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(p[i]);
  return v;
}

// ---- ByteWriter ----

void ByteWriter::U32(uint32_t v) {
  for (int i = 0; i < 4; ++i) U8(static_cast<uint8_t>(v >> (8 * i)));
}

void ByteWriter::U64(uint64_t v) {
  for (int i = 0; i < 8; ++i) U8(static_cast<uint8_t>(v >> (8 * i)));
}

void ByteWriter::F64(double v) { U64(std::bit_cast<uint64_t>(v)); }

void ByteWriter::String(std::string_view s) {
  U32(static_cast<uint32_t>(s.size()));
  Bytes(s);
}

// ---- ByteReader ----

bool ByteReader::U8(uint8_t* v) {
  if (remaining() < 1) return false;
  *v = static_cast<uint8_t>(bytes_[pos_]);
  pos_ += 1;
  return true;
}

bool ByteReader::U32(uint32_t* v) {
  if (remaining() < 4) return false;
  *v = LoadLe32(bytes_.data() + pos_);
  pos_ += 4;
  return true;
}

bool ByteReader::I32(int32_t* v) {
  uint32_t u = 0;
  if (!U32(&u)) return false;
  *v = static_cast<int32_t>(u);  // two's complement, defined since C++20
  return true;
}

bool ByteReader::U64(uint64_t* v) {
  if (remaining() < 8) return false;
  *v = LoadLe64(bytes_.data() + pos_);
  pos_ += 8;
  return true;
}

bool ByteReader::I64(int64_t* v) {
  uint64_t u = 0;
  if (!U64(&u)) return false;
  *v = static_cast<int64_t>(u);
  return true;
}

bool ByteReader::F64(double* v) {
  uint64_t u = 0;
  if (!U64(&u)) return false;
  *v = std::bit_cast<double>(u);
  return true;
}

bool ByteReader::Bytes(uint64_t n, std::string_view* out) {
  if (remaining() < n) return false;
  *out = bytes_.substr(pos_, static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return true;
}

// ---- FieldReader ----

Status FieldReader::U8(const char* f, uint8_t* v) { return r_.U8(v) ? Status() : Short(f, 1); }
Status FieldReader::U32(const char* f, uint32_t* v) { return r_.U32(v) ? Status() : Short(f, 4); }
Status FieldReader::I32(const char* f, int32_t* v) { return r_.I32(v) ? Status() : Short(f, 4); }
Status FieldReader::U64(const char* f, uint64_t* v) { return r_.U64(v) ? Status() : Short(f, 8); }
Status FieldReader::I64(const char* f, int64_t* v) { return r_.I64(v) ? Status() : Short(f, 8); }
Status FieldReader::F64(const char* f, double* v) { return r_.F64(v) ? Status() : Short(f, 8); }

Status FieldReader::Int(const char* f, int* v) {
  int32_t i = 0;
  LIPCART_RETURN_IF_ERROR(I32(f, &i));
  *v = i;
  return Status::Ok();
}

Status FieldReader::Bool(const char* f, bool* v) {
  uint8_t b = 0;
  LIPCART_RETURN_IF_ERROR(U8(f, &b));
  if (b > 1) return Invalid(std::string(f) + " is " + Num(b) + ", expected 0 or 1");
  *v = b != 0;
  return Status::Ok();
}

Status FieldReader::String(const char* f, std::string* s) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(U32(f, &n));
  if (n > max_string_bytes_) {
    return Invalid(std::string(f) + " is " + Num(n) + " bytes long, the limit is " +
                   Num(max_string_bytes_));
  }
  std::string_view v;
  LIPCART_RETURN_IF_ERROR(Bytes(f, n, &v));
  s->assign(v);
  return Status::Ok();
}

Status FieldReader::Bytes(const char* f, uint64_t n, std::string_view* v) {
  return r_.Bytes(n, v) ? Status() : Short(f, n);
}

Status FieldReader::Count(const char* f, uint32_t limit, uint64_t min_bytes_each, uint32_t* n) {
  LIPCART_RETURN_IF_ERROR(U32(f, n));
  if (*n > limit)
    return Invalid(std::string(f) + " " + Num(*n) + " exceeds the limit " + Num(limit));
  return Ensure(std::string(f) + " " + Num(*n), *n * min_bytes_each);
}

Status FieldReader::Doubles(const char* f, uint64_t expected, const std::string& why, double* out) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(U32(f, &n));
  if (n != expected) {
    return Invalid(std::string(f) + " has " + Num(n) + " values, expected " + Num(expected) + " (" +
                   why + ")");
  }
  LIPCART_RETURN_IF_ERROR(Ensure(f, uint64_t{n} * 8));
  for (uint32_t i = 0; i < n; ++i) LIPCART_RETURN_IF_ERROR(F64(f, &out[i]));
  return Status::Ok();
}

Status FieldReader::Ensure(const std::string& f, uint64_t bytes) const {
  return r_.remaining() >= bytes ? Status() : Short(f, bytes);
}

Status FieldReader::Finish() const {
  if (r_.remaining() == 0) return Status::Ok();
  return Invalid(Num(r_.remaining()) + " unexpected bytes after the last field");
}

Status FieldReader::Invalid(const std::string& message) const {
  return InvalidArgumentError(source_ + ": " + Where() + ": " + message);
}

Status FieldReader::EnumOutOfRange(const char* f, uint8_t value, uint8_t max) const {
  return Invalid(std::string(f) + " " + Num(value) + " is out of range (0.." + Num(max) + ")");
}

std::string FieldReader::Where() const {
  return where_ + (context_.empty() ? "" : " (" + context_ + ")");
}

Status FieldReader::Short(const std::string& f, uint64_t need) const {
  return DataLossError(source_ + ": truncated in " + Where() + ": " + f + " needs " + Num(need) +
                       " bytes at offset " + Num(r_.offset()) + ", " + Num(r_.remaining()) +
                       " left");
}

// ---- files ----

Result<std::string> ReadFileBytes(const std::filesystem::path& path, uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return IoError("cannot read " + path.string() + ": is a directory");
  }
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) return IoError("cannot open " + path.string() + ": " + ErrnoText(errno));
  std::string bytes;
  char buffer[1 << 16];
  while (true) {
    const size_t n = std::fread(buffer, 1, sizeof(buffer), f.get());
    if (bytes.size() + n > max_bytes) {
      return ResourceExhaustedError(path.string() + ": larger than the limit of " + Num(max_bytes) +
                                    " bytes");
    }
    bytes.append(buffer, n);
    if (n < sizeof(buffer)) break;
  }
  if (std::ferror(f.get()) != 0) {
    return IoError("cannot read " + path.string() + ": " + ErrnoText(errno));
  }
  return bytes;
}

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  static std::atomic<uint64_t> counter{0};
  const std::string target = path.string();
  // Same directory, so the rename cannot cross file systems; O_EXCL never clobbers.
  const std::string temp =
      target + ".tmp." + Num(static_cast<uint64_t>(::getpid())) + "." + Num(counter++);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    return IoError("cannot write " + target + ": cannot create " + temp + ": " + ErrnoText(errno));
  }
  auto fail = [&](const char* step, int err, bool close_fd) {
    if (close_fd) ::close(fd);
    ::unlink(temp.c_str());
    return IoError("cannot write " + target + ": " + step + " " + temp + ": " + ErrnoText(err));
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail("write to", n < 0 ? errno : EIO, true);
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("fsync of", errno, true);
  if (::close(fd) != 0) return fail("close of", errno, false);
  if (::rename(temp.c_str(), target.c_str()) != 0) return fail("rename from", errno, false);
  // Best effort: make the rename itself durable.
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    (void)::fsync(dir_fd);
    ::close(dir_fd);
  }
  return Status::Ok();
}

}  // namespace lipcart
