#include "util/service_notify.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "testing/notify_socket.h"

namespace {

using std::chrono::milliseconds;

// Sets the notify variables for one test and removes them afterwards.
struct NotifyEnvironment {
  NotifyEnvironment(const std::string& socket, const std::string& usec, const std::string& pid) {
    Set("NOTIFY_SOCKET", socket);
    Set("WATCHDOG_USEC", usec);
    Set("WATCHDOG_PID", pid);
  }
  ~NotifyEnvironment() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
  static void Set(const char* name, const std::string& value) {
    if (value.empty()) ::unsetenv(name); else ::setenv(name, value.c_str(), 1);
  }
};

TEST(ServiceNotifier, OutsideSystemdDoesNothing) {
  NotifyEnvironment env("", "", "");
  vpr::ServiceNotifier notifier;
  EXPECT_FALSE(notifier.enabled());
  EXPECT_FALSE(notifier.Ready());
  EXPECT_FALSE(notifier.WatchdogTick());
  EXPECT_EQ(notifier.watchdog_period().count(), 0);
}

TEST(ServiceNotifier, SendsReadyAndStoppingToTheSocket) {
  vpr::testing::NotifySocket socket;
  ASSERT_TRUE(socket.bound()) << socket.path();
  NotifyEnvironment env(socket.path(), "", "");
  vpr::ServiceNotifier notifier;
  ASSERT_TRUE(notifier.enabled());
  EXPECT_TRUE(notifier.Ready());
  EXPECT_EQ(socket.Receive(milliseconds(1000)), "READY=1");
  EXPECT_TRUE(notifier.Notify("STATUS=serving\nX=1"));
  EXPECT_EQ(socket.Receive(milliseconds(1000)), "STATUS=serving\nX=1");
  EXPECT_TRUE(notifier.Stopping());
  EXPECT_EQ(socket.Receive(milliseconds(1000)), "STOPPING=1");
}

TEST(ServiceNotifier, WatchdogEveryHalfPeriodOnlyForItsOwnPid) {
  vpr::testing::NotifySocket socket;
  {
    NotifyEnvironment other(socket.path(), "200000", std::to_string(::getpid() + 1));
    EXPECT_EQ(vpr::ServiceNotifier().watchdog_period().count(), 0) << "another process's watchdog";
  }
  NotifyEnvironment env(socket.path(), "200000", std::to_string(::getpid()));
  vpr::ServiceNotifier notifier;
  EXPECT_EQ(notifier.watchdog_period().count(), 200000);
  EXPECT_TRUE(notifier.WatchdogTick());  // the first at once
  EXPECT_EQ(socket.Receive(milliseconds(1000)), "WATCHDOG=1");
  EXPECT_FALSE(notifier.WatchdogTick());  // not again within period/2 = 100 ms
  std::this_thread::sleep_for(milliseconds(110));
  EXPECT_TRUE(notifier.WatchdogTick());
  EXPECT_EQ(socket.Receive(milliseconds(1000)), "WATCHDOG=1");
}

TEST(ServiceNotifier, RefusesARelativeSocketPath) {
  NotifyEnvironment env("relative/notify.sock", "", "");
  EXPECT_FALSE(vpr::ServiceNotifier().enabled());
}

}  // namespace
