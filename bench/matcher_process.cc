#include "matcher_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "util/check.h"

namespace vpr::bench {

std::string DefaultMatcherPath() {
  namespace fs = std::filesystem;
#ifdef VPR_MATCHER_EXE
  if (fs::exists(VPR_MATCHER_EXE)) return VPR_MATCHER_EXE;
#endif
  // Next to the benchmark in the build tree: build/bench/ -> build/matcher/vpr-matcher.
  const fs::path self = fs::read_symlink("/proc/self/exe");
  return (self.parent_path().parent_path() / "matcher" / "vpr-matcher").string();
}

MatcherProcess::MatcherProcess(const std::string& exe, std::vector<std::string> args, const std::string& log) {
  VPR_CHECK(::access(exe.c_str(), X_OK) == 0, "vpr-matcher not found at ", exe,
            " (build it: ninja vpr-matcher, or pass --matcher PATH)");
  args.insert(args.begin(), exe);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  VPR_CHECK(log_fd >= 0, "cannot create the matcher log ", log);
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  VPR_CHECK(pid_ > 0, "cannot fork to start ", exe);
}

int MatcherProcess::Stop() {
  if (pid_ <= 0) return status_;
  ::kill(pid_, SIGTERM);
  if (!WaitExit(10000)) {
    ::kill(pid_, SIGKILL);
    WaitExit(10000);
  }
  pid_ = -1;
  return status_;
}

double MatcherProcess::CpuMs() const {
  if (pid_ <= 0) return 0;
  std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
  std::string stat;
  std::getline(in, stat);
  // After "(comm)", which may hold blanks: field 3 is the state; utime and stime are fields 14 and 15.
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i)
    if (i >= 14) ticks += std::stod(field);
  return 1000.0 * ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

bool MatcherProcess::WaitExit(int timeout_ms) {
  for (int waited = 0; waited <= timeout_ms; waited += 5) {
    int s = 0;
    if (::waitpid(pid_, &s, WNOHANG) == pid_) {
      status_ = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace vpr::bench
