// vpr-matcher under systemd's notification protocol (Type=notify, WatchdogSec): started with
// NOTIFY_SOCKET naming the test's socket, it sends READY=1 once it serves, WATCHDOG=1 while it runs
// and STOPPING=1 on SIGTERM.
#include <gtest/gtest.h>

#include <cstdlib>

#include "matcher_fixture.h"
#include "testing/notify_socket.h"

namespace vpr::matcher_testing {
namespace {

class MatcherNotifyTest : public MatcherFixture {};

TEST_F(MatcherNotifyTest, ReadyWatchdogStopping) {
  vpr::testing::NotifySocket socket;
  ASSERT_TRUE(socket.bound());
  ::setenv("NOTIFY_SOCKET", socket.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "200000", 1);  // WATCHDOG_PID unset: the watchdog is the child's
  StartMatcher();
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  EXPECT_EQ(socket.Receive(kTimeout), "READY=1") << MatcherLog();
  // Already serving when it said so.
  auto client = Connect();
  for (int i = 0; i < 2; ++i) EXPECT_EQ(socket.Receive(Millis(2000)), "WATCHDOG=1") << "watchdog " << i;
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
  std::string state;
  while ((state = socket.Receive(Millis(1000))) == "WATCHDOG=1") {
  }
  EXPECT_EQ(state, "STOPPING=1");
}

}  // namespace
}  // namespace vpr::matcher_testing
