// Whole-file reads and writes shared by the TRC and label readers. Uses C stdio so that
// errors come back as errno values we can put into the message, and no exceptions escape.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "lipcart/labels.h"

namespace lipcart {
namespace {

std::string ErrnoText(int err) { return std::string(std::strerror(err)); }

}  // namespace

Result<std::string> ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return IoError("cannot read " + path.string() + ": is a directory");
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return IoError("cannot open " + path.string() + ": " + ErrnoText(errno));

  std::string text;
  // The size is only a hint (the file may change, or be a pipe); the loop reads to EOF.
  const auto size_hint = std::filesystem::file_size(path, ec);
  if (!ec && size_hint < (size_t{1} << 40)) text.reserve(static_cast<size_t>(size_hint) + 1);

  char buffer[1 << 16];
  while (true) {
    const size_t n = std::fread(buffer, 1, sizeof(buffer), f);
    text.append(buffer, n);
    if (n < sizeof(buffer)) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) return IoError("cannot read " + path.string() + ": " + ErrnoText(err));
  return text;
}

Status WriteTextFile(const std::filesystem::path& path, std::string_view text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return IoError("cannot create " + path.string() + ": " + ErrnoText(errno));
  const size_t written = text.empty() ? 0 : std::fwrite(text.data(), 1, text.size(), f);
  const int write_err = errno;
  // fclose flushes, so a full disk may only show up here.
  const bool close_failed = std::fclose(f) != 0;
  const int close_err = errno;
  if (written != text.size()) {
    return IoError("cannot write " + path.string() + ": " + ErrnoText(write_err));
  }
  if (close_failed) {
    return IoError("cannot write " + path.string() + ": " + ErrnoText(close_err));
  }
  return Status::Ok();
}

}  // namespace lipcart
