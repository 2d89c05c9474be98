// Explicit, value-typed errors for every call that can fail at run time (a lost link, an unknown
// camera, a malformed file). No exceptions cross the backend interface; callers test `ok()`.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace restock {

/// What kind of failure an Error reports; callers branch on this, people read `message`.
enum class ErrorCode {
  kInvalidArgument,  // a value the caller passed is out of its domain (NaN, wrong size, over a limit)
  kNotFound,         // a named thing (camera, file, product) does not exist
  kParseError,       // a file exists but its content is malformed
  kLinkLost,         // the backend stopped answering (remote robot, crashed simulator)
  kTimeout,          // the backend did not answer in time
  kUnavailable,      // the resource exists but cannot serve now (e.g. no GL context)
  kInternal,         // an invariant of ours broke
};

const char* ToString(ErrorCode code);

/// A failure with a message that names the file, field or value involved.
struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
};

/// Thrown only at user-input boundaries (scenario files, CLI options) where unwinding to the
/// caller is the natural response; carries the same Error.
class RestockError : public std::runtime_error {
 public:
  explicit RestockError(Error error)
      : std::runtime_error(error.message), error_(std::move(error)) {}
  const Error& error() const { return error_; }

 private:
  Error error_;
};

/// Either a value or an Error. A minimal stand-in for C++23 std::expected.
template <typename T>
class Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}  // NOLINT: implicit by design
  Expected(Error error) : state_(std::move(error)) {}  // NOLINT

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  /// The value; calling it on an error throws RestockError so a bug never reads garbage.
  const T& value() const& { Check(); return std::get<T>(state_); }
  T& value() & { Check(); return std::get<T>(state_); }
  // By value: `for (x : F().value())` would otherwise iterate a temporary destroyed before the loop.
  T value() && { Check(); return std::get<T>(std::move(state_)); }
  const Error& error() const { return std::get<Error>(state_); }

 private:
  void Check() const {
    if (!ok()) throw RestockError(std::get<Error>(state_));
  }
  std::variant<T, Error> state_;
};

/// Success or an Error, for calls that return nothing.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT
  static Status Ok() { return Status(); }
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

/// Shorthand for building an Error in return statements.
inline Error MakeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

/// Throws RestockError with an invalid-argument error; for user-input boundaries.
[[noreturn]] void ThrowInvalid(const std::string& message);

/// Throws RestockError with the status's error unless it is ok; for a verb that cannot go on.
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw RestockError(s.error());
}

}  // namespace restock
