// A program started as a separate process for an integration test (the real vpr-matcher,
// vpr-extractor, vpr, a helper, a discovery server): its stdout and stderr are read through a pipe by
// a thread, so a test can wait for a line to appear (WaitForOutput) instead of sleeping, and are also
// appended to a log file when one is given. The child gets SIGTERM when the test process dies
// (PR_SET_PDEATHSIG), and a live child is stopped (SIGTERM, then SIGKILL) and reaped on destruction,
// so no test leaves a process behind.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace vpr::testing {

class ChildProcess {
 public:
  using Millis = std::chrono::milliseconds;

  // Starts `exe` with `args`; its output is kept (Output) and, with `log_path`, appended to that file.
  ChildProcess(const std::string& exe, const std::vector<std::string>& args, const std::string& log_path = "") {
    // Everything the child needs is prepared before fork: after it only async-signal-safe calls.
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      ADD_FAILURE() << "pipe: " << std::strerror(errno);
      return;
    }
    if (!log_path.empty()) {
      log_fd_ = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (log_fd_ < 0) ADD_FAILURE() << "cannot open " << log_path << ": " << std::strerror(errno);
    }
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(126);  // the parent died before prctl took effect
      ::dup2(fds[1], 1);                        // dup2 clears O_CLOEXEC on the copies
      ::dup2(fds[1], 2);
      ::execve(argv[0], argv.data(), environ);
      ::_exit(127);
    }
    ::close(fds[1]);
    if (pid_ < 0) {
      ::close(fds[0]);
      ADD_FAILURE() << "cannot fork to start " << exe << ": " << std::strerror(errno);
      return;
    }
    reader_ = std::thread([this, fd = fds[0]] { ReadAll(fd); });
  }

  // A clean stop first (a killed Fast DDS process leaves its shared-memory files behind), then SIGKILL.
  ~ChildProcess() {
    if (running()) {
      ::kill(pid_, SIGTERM);
      if (!WaitExit(Millis(10000))) {
        ::kill(pid_, SIGKILL);
        WaitExit(Millis(10000));
      }
    }
    if (reader_.joinable()) reader_.join();  // the pipe closes when the child is gone
    if (log_fd_ >= 0) ::close(log_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() const { return pid_ > 0 && !exit_code_; }
  pid_t pid() const { return pid_; }

  // The exit code (128 + signal number when killed by a signal); nullopt when still running at the
  // deadline. Waits on a pidfd, not by sleeping; once it exited, also for the rest of its output.
  std::optional<int> WaitExit(Millis timeout) {
    if (exit_code_ || pid_ <= 0) return exit_code_;
    const int fd = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
    if (fd >= 0) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(timeout.count()));
      ::close(fd);
      Reap(WNOHANG);
    } else {
      // Kernels before 5.3 have no pidfd: poll waitpid instead.
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      while (!Reap(WNOHANG) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(Millis(5));
    }
    if (exit_code_) {
      // Its output ends when the pipe closes (a grandchild holding it open is given a second).
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait_for(lock, Millis(1000), [&] { return eof_; });
    }
    return exit_code_;
  }

  // Waits until the output contains `text`; false at the deadline or when the child exited first.
  bool WaitForOutput(const std::string& text, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return output_.find(text) != std::string::npos || eof_; }) &&
           output_.find(text) != std::string::npos;
  }

  // SIGTERM (the services' clean stop), then the exit code; a process that does not exit within
  // `timeout` is killed and reported as a failure.
  int Terminate(Millis timeout = Millis(20000)) { return StopWith(SIGTERM, "SIGTERM", timeout); }
  // SIGINT (Ctrl-C), likewise.
  int Interrupt(Millis timeout = Millis(30000)) { return StopWith(SIGINT, "SIGINT", timeout); }

  // SIGKILL (a crash: no clean stop, no save) and reap; the exit code (128 + 9).
  int Kill(Millis timeout = Millis(10000)) {
    if (!running()) return exit_code_.value_or(-1);
    ::kill(pid_, SIGKILL);
    return WaitExit(timeout).value_or(-1);
  }

  // Everything it wrote so far (stdout and stderr, interleaved as written).
  std::string Output() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return output_;
  }

 private:
  int StopWith(int signal, const char* name, Millis timeout) {
    if (!running()) return exit_code_.value_or(-1);
    ::kill(pid_, signal);
    const std::optional<int> code = WaitExit(timeout);
    if (code) return *code;
    ADD_FAILURE() << "process " << pid_ << " did not exit within " << timeout.count() << " ms of " << name
                  << "; killed";
    ::kill(pid_, SIGKILL);
    return WaitExit(Millis(10000)).value_or(-1);
  }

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
      if (log_fd_ >= 0 && ::write(log_fd_, buf, static_cast<size_t>(n)) != n) {
        // A log file that cannot be written loses only the copy: the output is kept in memory.
      }
      changed_.notify_all();
    }
    ::close(fd);
  }

  bool Reap(int flags) {
    int status = 0;
    if (::waitpid(pid_, &status, flags) != pid_) return false;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }

  pid_t pid_ = -1;
  int log_fd_ = -1;
  std::optional<int> exit_code_;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string output_;
  bool eof_ = false;
};

}  // namespace vpr::testing
