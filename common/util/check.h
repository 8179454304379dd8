// Throwing checks for user-facing errors (FAISS FAISS_THROW_IF_NOT_FMT style).
// Every failure carries the values involved and a sentence a user can act on.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vpr {

// The one exception type the library throws for bad input, missing files or corrupt data.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
template <typename... Args>
std::string Concat(const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}
}  // namespace detail

template <typename... Args>
[[noreturn]] void Fail(const Args&... args) {
  throw Error(detail::Concat(args...));
}

}  // namespace vpr

// VPR_CHECK(cond, "message parts", value, ...): throws vpr::Error when cond is false.
#define VPR_CHECK(cond, ...)          \
  do {                                \
    if (!(cond)) ::vpr::Fail(__VA_ARGS__); \
  } while (0)
