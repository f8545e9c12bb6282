// Expected<T>: a value or an error message, for functions that read user input.
//
// DESIGN §2: library functions that read user input never throw and never exit; they return
// either a value or a one-line message of the form "file:line: what is wrong". Tools print the
// message on stderr and exit with code 2.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace gaitspace {

// An error message; one line, already prefixed with its location when one is known.
struct Error {
  std::string message;
};

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  Expected(Error error) : v_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(v_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(v_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(v_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  // The error message; only valid when !ok().
  const std::string& error() const {
    assert(!ok());
    return std::get<1>(v_).message;
  }
  // Moves the error out, e.g. to return it from a caller with another value type.
  Error take_error() && {
    assert(!ok());
    return std::get<1>(std::move(v_));
  }

 private:
  std::variant<T, Error> v_;
};

// Status: success or an error message, for functions with no value to return.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : message_(std::move(error.message)), ok_(false) {}  // NOLINT

  static Status Ok() { return Status(); }
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const std::string& error() const { return message_; }

 private:
  std::string message_;
  bool ok_ = true;
};

}  // namespace gaitspace
