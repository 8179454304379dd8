// Helpers shared by the tests of common/: checking vpr::Error messages, temporary folders, the
// shared data folder, and environment variables set for one scope.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "util/check.h"

namespace vpr::testing {

// Runs `f`, which must throw vpr::Error; returns its message. Records a failure (and returns "") when
// it returns normally or throws anything else.
template <typename F>
std::string ErrorMessage(F&& f) {
  try {
    f();
  } catch (const vpr::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected vpr::Error, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected vpr::Error, nothing was thrown";
  return "";
}

inline bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace vpr::testing

// EXPECT_VPR_ERROR(statement, "part", ...): the statement throws vpr::Error whose message contains
// every part.
#define EXPECT_VPR_ERROR(statement, ...)                                                 \
  do {                                                                                   \
    const std::string vpr_msg_ = ::vpr::testing::ErrorMessage([&] { (void)(statement); }); \
    for (const std::string& vpr_part_ : std::vector<std::string>{__VA_ARGS__})           \
      EXPECT_TRUE(::vpr::testing::Contains(vpr_msg_, vpr_part_))                          \
          << "message '" << vpr_msg_ << "' lacks '" << vpr_part_ << "'";                  \
  } while (0)

namespace vpr::testing {

// A fresh folder under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "vpr_test_" + std::to_string(::getpid());
    if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
    for (char& ch : name)
      if (ch == '/') ch = '_';
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path() const { return path_.string(); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  // Writes `text` to `name` in the folder and returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = File(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// Sets (or, with nullopt, unsets) an environment variable for the scope; restores it after.
class ScopedEnv {
 public:
  ScopedEnv(std::string name, const std::optional<std::string>& value) : name_(std::move(name)) {
    if (const char* old = std::getenv(name_.c_str())) old_ = old;
    if (value) {
      ::setenv(name_.c_str(), value->c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_.c_str(), old_->c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

// The whole file as text ("" when it cannot be read).
inline std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// $VPR_SHARED_DIR (set by CTest), or ../shared.
inline std::string SharedDataDir() {
  const char* env = std::getenv("VPR_SHARED_DIR");
  return env && *env ? env : "../shared";
}

// Whether the shared squeezenet1.1_places365 model and the Gardens Point traverses are there; tests
// that need them skip with NoSqueezeNetOrGardensPoint() otherwise.
inline bool HaveSqueezeNetAndGardensPoint() {
  const std::string root = SharedDataDir();
  return std::filesystem::is_directory(root + "/models/squeezenet1.1_places365") &&
         std::filesystem::is_directory(root + "/datasets/gardens_point_walking/day_left") &&
         std::filesystem::is_directory(root + "/datasets/gardens_point_walking/night_right");
}
inline std::string NoSqueezeNetOrGardensPoint() {
  return "needs $VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=" + SharedDataDir() +
         ")";
}

}  // namespace vpr::testing
