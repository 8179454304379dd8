// A value or the reason there is none: for failures that are normal and counted (one corrupt frame,
// one malformed camera sample), where throwing would turn routine bad input into control flow.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "util/check.h"

namespace vpr::extractor {

template <typename T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT: implicit, so `return mat;` works
  static Expected Failure(std::string reason) { return Expected(std::move(reason), 0); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Throws vpr::Error with the reason when there is no value (a caller that did not check).
  T& value() {
    VPR_CHECK(ok(), "no value: ", error_);
    return *value_;
  }
  const T& value() const {
    VPR_CHECK(ok(), "no value: ", error_);
    return *value_;
  }
  // Empty when ok().
  const std::string& error() const { return error_; }

 private:
  Expected(std::string reason, int) : error_(std::move(reason)) {}
  std::optional<T> value_;
  std::string error_;
};

}  // namespace vpr::extractor
