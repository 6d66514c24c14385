// Errors for bad data from outside (STYLE.md "Errors", channel 2).
//
// A Status is ok or carries one message that names what was wrong and where: the file, the line
// or byte offset, the field and the value ("bunny.ply: byte 1043: face 17 has index 9000 but the
// file has 3000 vertices"). Expected<T> is a value or such a Status. The library never throws
// across its API and never aborts on bad input.
#pragma once

#include <fmt/format.h>

#include <string>
#include <utility>
#include <variant>

#include "tessera/core/assert.h"

namespace tessera {

class Status {
 public:
  Status() = default;  // ok
  static Status ok() { return Status(); }
  static Status error(std::string message) {
    Status s;
    s.failed_ = true;
    s.message_ = std::move(message);
    return s;
  }
  template <typename... Args>
  static Status errorf(fmt::format_string<Args...> format, Args&&... args) {
    return error(fmt::format(format, std::forward<Args>(args)...));
  }

  [[nodiscard]] bool isOk() const { return !failed_; }
  explicit operator bool() const { return !failed_; }
  const std::string& message() const { return message_; }

  // Prefixes the message with context ("while reading scene.json: ..."), keeping ok as ok.
  Status withContext(const std::string& context) const {
    if (!failed_) return *this;
    return error(context + ": " + message_);
  }

 private:
  bool failed_ = false;
  std::string message_;
};

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}        // NOLINT: implicit by design
  Expected(Status status) : v_(std::move(status)) {  // NOLINT
    TESSERA_ASSERT(!std::get<Status>(v_).isOk(), "Expected<T> built from an ok Status");
  }

  bool hasValue() const { return v_.index() == 0; }
  explicit operator bool() const { return hasValue(); }

  T& value() & {
    TESSERA_ASSERT(hasValue(), "Expected::value() on an error");
    return std::get<0>(v_);
  }
  const T& value() const& {
    TESSERA_ASSERT(hasValue(), "Expected::value() on an error");
    return std::get<0>(v_);
  }
  T&& value() && {
    TESSERA_ASSERT(hasValue(), "Expected::value() on an error");
    return std::get<0>(std::move(v_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Status& status() const {
    static const Status kOk;
    return hasValue() ? kOk : std::get<1>(v_);
  }
  const std::string& error() const { return status().message(); }

 private:
  std::variant<T, Status> v_;
};

// Returns early from a function returning Status or Expected<U> when `expr` (a Status) failed.
#define TESSERA_TRY(expr)                                 \
  do {                                                    \
    ::tessera::Status tessera_try_status_ = (expr);       \
    if (!tessera_try_status_) return tessera_try_status_; \
  } while (false)

}  // namespace tessera
