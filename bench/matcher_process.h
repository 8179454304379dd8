// vpr-matcher as a child process of a benchmark: output to a log file, SIGTERM (then SIGKILL) when
// stopped or destroyed, and SIGTERM should the benchmark die (PR_SET_PDEATHSIG): nothing is left behind.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace vpr::bench {

// The vpr-matcher the build made (VPR_MATCHER_EXE), else the one next to this benchmark's build folder.
std::string DefaultMatcherPath();

class MatcherProcess {
 public:
  // Starts `exe args...`; throws vpr::Error when exe is not executable or the log cannot be created.
  MatcherProcess(const std::string& exe, std::vector<std::string> args, const std::string& log);
  ~MatcherProcess() { Stop(); }
  MatcherProcess(const MatcherProcess&) = delete;
  MatcherProcess& operator=(const MatcherProcess&) = delete;

  // Exit status once stopped (clean stop: 0).
  int Stop();
  // CPU time the running matcher used so far (user + system, all threads; /proc/PID/stat, in ticks
  // of 10 ms), in ms; 0 once stopped.
  double CpuMs() const;

 private:
  bool WaitExit(int timeout_ms);
  pid_t pid_ = -1;
  int status_ = -1;
};

}  // namespace vpr::bench
