// The one error type of stereocast.
//
// Everything that reads input (files, streams, poses, user parameters) returns a Status or a
// Result<T>. Exceptions thrown by third-party libraries are caught where they are called and
// turned into a Status; programming mistakes are assertions, never Status values.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace stereocast {

// Stable identifiers of what went wrong. Their names (see error_code_name) are part of the
// interface: tests and scripts match them.
enum class ErrorCode {
  kOk = 0,
  kInvalidArgument,     // a parameter that can never be valid (NaN, negative size, ...)
  kSingularCamera,      // a projection matrix P that cannot be inverted
  kSizeMismatch,        // planes that must have equal sizes do not
  kEyeBehindScreen,     // an eye on or behind the display's screen plane
  kIoError,             // a file that cannot be opened, read or written
  kUnsupportedFormat,   // a file that is readable but not in a form we accept
  kParseError,          // malformed text input (JSON, CSV)
  kCorruptStream,       // a bitstream that violates its specification (spec/bitstream.md)
  kUnsupportedVersion,  // a bitstream of a major version this build does not read
  kLimitExceeded,       // input larger than the limits the caller set (before allocating)
  kTooFewMatches,       // a stereo pair with too few reliable correspondences to encode
  kUnsupportedInput,    // valid input this version cannot process (e.g. a rig no rectification
                        // handles), as opposed to input that is wrong
};

std::string_view error_code_name(ErrorCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "kind: message", e.g. "size_mismatch: colour is 640x480 but delta is 320x240".
  std::string to_string() const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}        // NOLINT: implicit by design
  Result(Status status) : state_(std::move(status)) {  // NOLINT: implicit by design
    assert(!std::get<Status>(state_).ok() && "a Result built from a Status must be an error");
  }

  bool ok() const { return std::holds_alternative<T>(state_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(state_);
  }
  T& value() & { return std::get<T>(state_); }
  const T& value() const& { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  // The value, or `fallback` when this is an error.
  T value_or(T fallback) const& { return ok() ? value() : std::move(fallback); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> state_;
};

}  // namespace stereocast

#define STEREOCAST_CONCAT_INNER_(a, b) a##b
#define STEREOCAST_CONCAT_(a, b) STEREOCAST_CONCAT_INNER_(a, b)

// `STEREOCAST_ASSIGN_OR_RETURN(lhs, expr)`: evaluates `expr` (a Result<T>); on error returns
// its Status from the enclosing function, else moves the value into `lhs`, which may be a
// declaration (`auto image`, `const Rig rig`) or an existing variable.
// `expr` may contain commas (it is the macro's trailing arguments); `lhs` may not. It expands
// to several statements: under an `if`, give it braces.
#define STEREOCAST_ASSIGN_OR_RETURN(lhs, ...)                                              \
  STEREOCAST_ASSIGN_OR_RETURN_IMPL_(STEREOCAST_CONCAT_(stereocast_result_, __LINE__), lhs, \
                                    __VA_ARGS__)
#define STEREOCAST_ASSIGN_OR_RETURN_IMPL_(result, lhs, ...) \
  auto result = (__VA_ARGS__);                              \
  if (!result.ok()) return result.status();                 \
  lhs = std::move(result).value()

// Return from the enclosing function if `expr` (a Status) is an error.
#define STEREOCAST_RETURN_IF_ERROR(expr)                     \
  do {                                                       \
    ::stereocast::Status stereocast_status_ = (expr);        \
    if (!stereocast_status_.ok()) return stereocast_status_; \
  } while (0)
