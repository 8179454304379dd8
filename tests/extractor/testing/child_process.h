// The real vpr-extractor (or any program) started as a separate process for an integration test:
// stdout and stderr are read through a pipe by a thread, so a test can wait for a line to appear
// (WaitForOutput) instead of sleeping. Killed and reaped on destruction: no test leaves one running.
#pragma once

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace vpr::extractor_testing {

class ChildProcess {
 public:
  using Millis = std::chrono::milliseconds;

  ChildProcess(const std::string& exe, const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) {
      ADD_FAILURE() << "pipe: " << std::strerror(errno);
      return;
    }
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int rc = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
      ::close(fds[0]);
      pid_ = -1;
      ADD_FAILURE() << "cannot start " << exe << ": " << std::strerror(rc);
      return;
    }
    reader_ = std::thread([this, fd = fds[0]] { ReadAll(fd); });
  }

  ~ChildProcess() {
    if (pid_ > 0 && !exit_code_) {
      ::kill(pid_, SIGKILL);
      Reap(0);
    }
    if (reader_.joinable()) reader_.join();  // the pipe closes when the child is gone
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits until the output contains `text`; false at the deadline or when the child exited first.
  bool WaitForOutput(const std::string& text, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return output_.find(text) != std::string::npos || eof_; }) &&
           output_.find(text) != std::string::npos;
  }

  // The exit code (128 + signal when killed); nullopt when still running at the deadline. The end
  // of the output (the pipe closing) marks the exit, then waitpid reaps it.
  std::optional<int> WaitExit(Millis timeout) {
    if (exit_code_ || pid_ <= 0) return exit_code_;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!changed_.wait_for(lock, timeout, [&] { return eof_; })) return std::nullopt;
    }
    Reap(0);
    return exit_code_;
  }

  // SIGINT (the service's clean stop), then the exit code; killed and reported when it hangs.
  int Interrupt(Millis timeout = Millis(30000)) {
    if (pid_ <= 0 || exit_code_) return exit_code_.value_or(-1);
    ::kill(pid_, SIGINT);
    const std::optional<int> code = WaitExit(timeout);
    if (!code) {
      ADD_FAILURE() << "process " << pid_ << " did not exit within " << timeout.count() << " ms of SIGINT; killed";
      ::kill(pid_, SIGKILL);
      Reap(0);
      return -1;
    }
    return *code;
  }

  std::string Output() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return output_;
  }

 private:
  void ReadAll(int fd) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (n <= 0) {
        eof_ = true;
        changed_.notify_all();
        break;
      }
      output_.append(buf, static_cast<size_t>(n));
      changed_.notify_all();
    }
    ::close(fd);
  }

  void Reap(int flags) {
    int status = 0;
    if (::waitpid(pid_, &status, flags) == pid_)
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string output_;
  bool eof_ = false;
};

}  // namespace vpr::extractor_testing
