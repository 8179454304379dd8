// vpr-matcher: the reference database of one vocabulary, served over DDS (docs/dds.md). Flags bind to
// MatcherOptions (matcher_flags.h); SIGINT/SIGTERM ask for a clean stop (threads stopped, database
// saved, DDS entities deleted, exit 0). Exit 1 when it cannot start or the final save fails, 2 on bad
// usage.
#include <atomic>
#include <csignal>
#include <exception>
#include <set>
#include <string>

#include "matcher_flags.h"
#include "matcher_options.h"
#include "matcher_service.h"
#include "util/command_line.h"
#include "util/log.h"

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

void OnSignal(int) { g_interrupted = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Serves a reference database over DDS: enrols REFERENCE descriptors, answers QUERY descriptors with "
      "their best matches, runs commands (save, ping, remove) and publishes its status.",
      "vpr-matcher"};
  vpr::SetUpCommandLine(app);
  vpr::matcher::MatcherOptions options;
  vpr::matcher::AddMatcherFlags(app, &options);
  if (const std::optional<int> exit = vpr::ParseCommandLine(app, argc, argv)) return *exit;
  vpr::ProcessLog().SetId(options.matcher_id);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    vpr::matcher::MatcherService service(options);
    service.run(&g_interrupted);
  } catch (const std::exception& e) {
    // A database file that could not be loaded is left exactly as it was: saving needs a started service.
    vpr::LogError(e.what());
    vpr::ProcessLog().FlushRepeats(true);
    return vpr::kExitError;
  }
  vpr::ProcessLog().FlushRepeats(true);
  vpr::LogInfo("stopped");
  return 0;
}
