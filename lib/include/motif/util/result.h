// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "motif/util/check.h"

namespace motif {

// Error categories for data that comes from outside (files, packets, CLI, configs).
enum class ErrorCode { kInvalidArgument, kParse, kIo, kNotFound, kUnsupported };

// An error with a position: `file` and 1-based `line` when known (line 0 = unknown).
struct Error {
  ErrorCode code = ErrorCode::kInvalidArgument;
  std::string message;
  std::string file;
  int line = 0;

  // "<file>:<line>: <message>" (or shorter when the position is unknown).
  std::string ToString() const {
    std::string out;
    if (!file.empty()) {
      out += file;
      out += ':';
      if (line > 0) {
        out += std::to_string(line);
        out += ':';
      }
      out += ' ';
    }
    out += message;
    return out;
  }
};

// Either a value or an Error. Access to the wrong alternative is a programmer error.
template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}            // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}        // NOLINT
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & {
    MOTIF_CHECK(ok(), "Result::value() on an error");
    return std::get<0>(v_);
  }
  const T& value() const& {
    MOTIF_CHECK(ok(), "Result::value() on an error");
    return std::get<0>(v_);
  }
  T&& value() && {
    MOTIF_CHECK(ok(), "Result::value() on an error");
    return std::get<0>(std::move(v_));
  }
  const Error& error() const {
    MOTIF_CHECK(!ok(), "Result::error() on a value");
    return std::get<1>(v_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> v_;
};

// Result without a value.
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

inline Error InvalidArgument(std::string message) {
  return Error{ErrorCode::kInvalidArgument, std::move(message), {}, 0};
}

}  // namespace motif
