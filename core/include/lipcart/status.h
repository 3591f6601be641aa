// Errors as values. Every fallible function at a library boundary returns a Status or a
// Result<T>; nothing in core throws across its public API. Messages say what was wrong and
// where (file, line, phone index, field), so callers can show them to users unchanged.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace lipcart {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // the caller's input is malformed (file contents, phones, options)
  kNotFound,            // a named thing (file, marker, phone, model) does not exist
  kFailedPrecondition,  // the call is not valid in the object's current state
  kOutOfRange,          // a value is outside the range the call accepts
  kDataLoss,            // a stored file is truncated or corrupt
  kIoError,             // the operating system refused a read or write
  kResourceExhausted,   // a configured limit was reached
  kInternal,            // an invariant of lipcart itself was broken
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "INVALID_ARGUMENT: x.lab:3: ..." for logs and CLI output.
  std::string ToString() const;

  // Returns a copy whose message is prefixed with `context` and ": ".
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgumentError(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFoundError(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status FailedPreconditionError(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status OutOfRangeError(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status DataLossError(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status ResourceExhaustedError(std::string m) {
  return {StatusCode::kResourceExhausted, std::move(m)};
}
inline Status InternalError(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    assert(!std::get<Status>(v_).ok() && "Result constructed from an OK status");
  }

  bool ok() const { return std::holds_alternative<T>(v_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(v_); }

  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace lipcart

#define LIPCART_CONCAT_INNER_(a, b) a##b
#define LIPCART_CONCAT_(a, b) LIPCART_CONCAT_INNER_(a, b)

#define LIPCART_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::lipcart::Status lipcart_status_ = (expr);        \
    if (!lipcart_status_.ok()) return lipcart_status_; \
  } while (0)

#define LIPCART_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                   \
  if (!tmp.ok()) return tmp.status();                  \
  lhs = std::move(tmp).value()

#define LIPCART_ASSIGN_OR_RETURN(lhs, expr) \
  LIPCART_ASSIGN_OR_RETURN_IMPL_(LIPCART_CONCAT_(lipcart_result_, __LINE__), lhs, expr)
