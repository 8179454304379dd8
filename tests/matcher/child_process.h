// A program started as a separate process for an integration test (fork + exec), with stdout and
// stderr going to a log file; killed and reaped on destruction, so no test leaves one running.
#pragma once

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace vpr::matcher_testing {

class ChildProcess {
 public:
  using Millis = std::chrono::milliseconds;

  // Starts `exe` with `args`; stdout and stderr are appended to `log_path`. The child gets SIGTERM
  // when the test process dies (PR_SET_PDEATHSIG), so even a crashed test leaves no process behind.
  ChildProcess(const std::string& exe, const std::vector<std::string>& args, std::string log_path)
      : log_path_(std::move(log_path)) {
    // Everything the child needs is prepared before fork: after it only async-signal-safe calls.
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    const int log_fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      ADD_FAILURE() << "cannot open " << log_path_ << ": " << std::strerror(errno);
      return;
    }
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(126);  // the parent died before prctl took effect
      ::dup2(log_fd, 1);
      ::dup2(log_fd, 2);
      ::execve(argv[0], argv.data(), environ);
      ::_exit(127);
    }
    ::close(log_fd);
    if (pid_ < 0) ADD_FAILURE() << "cannot fork to start " << exe << ": " << std::strerror(errno);
  }

  // A clean stop first (a killed Fast DDS process leaves its shared-memory files behind), then SIGKILL.
  ~ChildProcess() {
    if (!running()) return;
    ::kill(pid_, SIGTERM);
    if (WaitExit(Millis(10000))) return;
    ::kill(pid_, SIGKILL);
    WaitExit(Millis(10000));
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() const { return pid_ > 0 && !exit_code_; }
  pid_t pid() const { return pid_; }

  // The exit code (128 + signal number when killed by a signal); nullopt when still running at the
  // deadline. Waits on a pidfd, not by sleeping.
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
      while (!Reap(WNOHANG) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(Millis(5));
    }
    return exit_code_;
  }

  // SIGTERM (a clean stop), then the exit code; a process that does not exit within `timeout` is
  // killed and reported as a failure.
  int Terminate(Millis timeout = Millis(20000)) {
    if (!running()) return exit_code_.value_or(-1);
    ::kill(pid_, SIGTERM);
    const std::optional<int> code = WaitExit(timeout);
    if (!code) {
      ADD_FAILURE() << "process " << pid_ << " did not exit within " << timeout.count() << " ms of SIGTERM; killed";
      ::kill(pid_, SIGKILL);
      return WaitExit(Millis(10000)).value_or(-1);
    }
    return *code;
  }

  // SIGKILL (a crash: no clean stop, no save) and reap; the exit code (128 + 9).
  int Kill(Millis timeout = Millis(10000)) {
    if (!running()) return exit_code_.value_or(-1);
    ::kill(pid_, SIGKILL);
    return WaitExit(timeout).value_or(-1);
  }

  // Everything it wrote so far.
  std::string Log() const {
    std::ifstream in(log_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  bool Reap(int flags) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, flags);
    if (r != pid_) return false;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }

  std::string log_path_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace vpr::matcher_testing
