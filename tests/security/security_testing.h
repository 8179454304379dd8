// What the DDS-Security tests share: credentials made by deploy/security/make_credentials.sh at test
// time, per-test copies of credential folders, and a listener that waits for matches and samples.
//
// The deployments are made once per build and script version (their folder name carries a hash of
// the script), by whichever test process comes first under a file lock; every other test process
// reuses them. A test that changes credentials works on its own copy (CopyOf, CopyDeployment).
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "testing/child_process.h"

namespace vpr::security_testing {

namespace fs = std::filesystem;
using Millis = std::chrono::milliseconds;
inline constexpr Millis kTimeout{20000};

inline const std::string kScript = VPR_MAKE_CREDENTIALS;  // deploy/security/make_credentials.sh

inline bool HaveOpenssl() { return std::system("command -v openssl >/dev/null 2>&1") == 0; }

// Skips the current test when openssl (which the script needs) is missing.
#define VPR_REQUIRE_OPENSSL()                                                                     \
  do {                                                                                            \
    if (!::vpr::security_testing::HaveOpenssl()) GTEST_SKIP() << "openssl not found (Debian: openssl)"; \
  } while (0)

// Runs the script with `args`; returns its exit code and puts its output in `*output`.
inline int RunScript(const std::vector<std::string>& args, std::string* output = nullptr) {
  vpr::testing::ChildProcess p("/bin/bash", [&] {
    std::vector<std::string> all{kScript};
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }());
  const std::optional<int> code = p.WaitExit(Millis(120000));
  if (output) *output = p.Output();
  return code.value_or(-1);
}

// Runs the script and fails the test (with its output) unless it succeeds.
inline void MakeCredentials(const std::vector<std::string>& args) {
  std::string output;
  const int code = RunScript(args, &output);
  ASSERT_EQ(code, 0) << "make_credentials.sh failed:\n" << output;
}

// A temporary folder of this test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? info->name() : "test";
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests: "IsNamed/key"
    path_ = fs::temp_directory_path() / ("vpr_security_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
}

// The deployments every test reads (folders OUT/participants/NAME), made once:
//   main:    every role, domains 0-232; "gone" revoked with --revoke; "moved" issued as mapper, its
//            folder kept (Kept("moved"): what its old host still has, with the revocation list of
//            then), then re-issued as localiser (the first certificate revoked)
//   rogue:   another CA, with the same participant names as main ("m1", "robot1")
//   domain5: --domains 5
//   fleet1:  --namespace fleet1
class Deployments {
 public:
  static const Deployments& Get() {
    static const Deployments* d = new Deployments();
    return *d;
  }
  std::string Participant(const std::string& deployment, const std::string& name) const {
    return (root_ / deployment / "participants" / name).string();
  }
  std::string Root(const std::string& deployment) const { return (root_ / deployment).string(); }
  std::string Kept(const std::string& name) const { return (root_ / "kept" / name).string(); }
  bool ok() const { return ok_; }

 private:
  Deployments() {
    const size_t script_hash = std::hash<std::string>{}(ReadText(kScript));
    root_ = fs::path(VPR_SECURITY_TEST_DIR) / ("credentials-" + std::to_string(script_hash));
    fs::create_directories(root_.parent_path());
    const std::string lock_path = root_.string() + ".lock";
    const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0600);
    ::flock(fd, LOCK_EX);  // released when this process exits or below
    if (fs::exists(root_ / "complete")) {
      ok_ = true;
    } else {
      fs::remove_all(root_);
      ok_ = Make();
      if (ok_) std::ofstream(root_ / "complete") << "made by make_credentials.sh\n";
    }
    ::flock(fd, LOCK_UN);
    ::close(fd);
  }

  bool Make() {
    const std::string main = Root("main"), rogue = Root("rogue");
    auto run = [](const std::vector<std::string>& args) {
      std::string output;
      const bool ok = RunScript(args, &output) == 0;
      if (!ok) ADD_FAILURE() << "make_credentials.sh failed:\n" << output;
      return ok;
    };
    const std::string kept = Kept("moved");
    fs::create_directories(root_ / "kept");
    return run({main, "m1:matcher", "robot1:mapper", "loc1:localiser", "adm1:admin", "obs1:observer", "cam1:camera",
                "ops:admin+mapper", "gone:mapper", "moved:mapper"}) &&
           (fs::copy(main + "/participants/moved", kept), true) &&  // what the old host keeps
           run({main, "moved:localiser"}) && run({"--revoke", "gone", main}) &&
           run({rogue, "m1:matcher", "robot1:mapper"}) && run({"--domains", "5", Root("domain5"), "d5:mapper"}) &&
           run({"--namespace", "fleet1", Root("fleet1"), "nsmap:mapper", "nsmatch:matcher"});
  }

  fs::path root_;
  bool ok_ = false;
};

// A copy of a credentials folder in `into`, to change a file of.
inline std::string CopyOf(const std::string& folder, const TempDir& into, const std::string& name = "copy") {
  const std::string to = into / name;
  fs::copy(folder, to, fs::copy_options::recursive);
  return to;
}

// Waits for a writer's or reader's matches and a reader's samples of type T; `Of` keeps the ones a
// predicate picks (e.g. one client's).
template <typename T>
class Endpoint : public eprosima::fastdds::dds::DataWriterListener, public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    Matched(s.current_count);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    Matched(s.current_count);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(sample);
      cv_.notify_all();
    }
  }
  bool WaitMatched(int count, Millis timeout = kTimeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_ >= count; });
  }
  bool WaitSamples(size_t n, Millis timeout = kTimeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return received_.size() >= n; });
  }
  int matched() {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  std::vector<T> Received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  void Matched(int count) {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = count;
    cv_.notify_all();
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  int matched_ = 0;
  std::vector<T> received_;
};

// Polls `condition` every 10 ms until it holds or `timeout` passes (for counters Fast DDS's threads
// raise, where there is no event to wait on).
inline bool WaitUntil(const std::function<bool()>& condition, Millis timeout = kTimeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(Millis(10));
  }
  return true;
}

}  // namespace vpr::security_testing
