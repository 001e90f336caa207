// Status / StatusOr: results for anything a user, a file or the network can cause.
// Mapped to gRPC codes only in server/.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace hvc {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,
  kNotFound,
  kOutOfRange,
  kFailedPrecondition,
  kResourceExhausted,
  kDataLoss,
  kUnavailable,
  kInternal,
  kPermissionDenied,
};

const char* status_code_name(StatusCode code);

// Text a user gave, quoted for an error message and cut to a bounded prefix: 'abc', or
// 'abcdef...' (8000 characters). Messages echo what was wrong without echoing a flood (an
// 8000-character name would overflow gRPC's metadata and come back as another error).
std::string quote_input(std::string_view text, std::size_t max_chars = 64);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: message"
  std::string to_string() const;

  // Prefixes context to the message ("while reading x: ..."), keeping the code.
  Status with_context(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status ok_status() { return Status(); }
inline Status invalid_argument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status not_found(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status out_of_range(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status failed_precondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status resource_exhausted(std::string m) {
  return {StatusCode::kResourceExhausted, std::move(m)};
}
inline Status data_loss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status internal_error(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status permission_denied(std::string m) {
  return {StatusCode::kPermissionDenied, std::move(m)};
}

// Reading the value of a StatusOr that holds an error is a bug in the caller: it stops the
// process with the error's message instead of reading an empty optional.
[[noreturn]] void die_on_value_of_error(const Status& status);

template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    assert(!status_.ok() && "StatusOr built from an OK status without a value");
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() & { return checked(); }
  const T& value() const& { return checked(); }
  T&& value() && { return std::move(checked()); }
  T* operator->() { return &checked(); }
  const T* operator->() const { return &checked(); }
  T& operator*() & { return checked(); }
  const T& operator*() const& { return checked(); }

 private:
  T& checked() {
    if (!value_) die_on_value_of_error(status_);
    return *value_;
  }
  const T& checked() const {
    if (!value_) die_on_value_of_error(status_);
    return *value_;
  }

  Status status_;
  std::optional<T> value_;
};

}  // namespace hvc

#define HVC_CONCAT_INNER(a, b) a##b
#define HVC_CONCAT(a, b) HVC_CONCAT_INNER(a, b)

// Returns the Status from the enclosing function when expr is not OK.
#define HVC_RETURN_IF_ERROR(expr)              \
  do {                                         \
    ::hvc::Status hvc_status_ = (expr);        \
    if (!hvc_status_.ok()) return hvc_status_; \
  } while (0)

// HVC_ASSIGN_OR_RETURN(lhs, statusor_expr): assigns the value or returns the status.
#define HVC_ASSIGN_OR_RETURN(lhs, expr) \
  HVC_ASSIGN_OR_RETURN_IMPL(HVC_CONCAT(hvc_statusor_, __LINE__), lhs, expr)
#define HVC_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  if (!tmp.ok()) return tmp.status();             \
  lhs = std::move(tmp).value()
