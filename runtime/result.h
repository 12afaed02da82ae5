#pragma once
// The runtime's one error model: a Status (ok, or a failure: a message that names the file it
// concerns, and whether the input is at fault or the environment) and Result<T> (a value or a
// failed Status). Runtime code never throws across its API and never exits.
#include <string>
#include <utility>
#include <variant>

namespace r3dm {

class Status {
 public:
  Status() = default;
  // An environment or I/O failure (exit status 3 in the CLI).
  static Status error(std::string message) { return Status(std::move(message)); }
  // The input itself is wrong: a corrupt tile, a file that is not what it must be (exit 1).
  static Status input_error(std::string message) {
    Status s(std::move(message));
    s.input_ = true;
    return s;
  }
  bool ok() const { return !failed_; }
  bool input() const { return input_; }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  bool input_ = false;
  std::string message_;
};

template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT: implicit by design
  Result(Status status) : v_(std::move(status)) {}  // NOLINT
  bool ok() const { return v_.index() == 0; }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T& operator*() { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  Status status() const { return ok() ? Status() : std::get<1>(v_); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace r3dm
