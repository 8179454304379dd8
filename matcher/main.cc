// vpr-matcher: the reference database of one vocabulary, served over DDS (docs/dds.md). Flags bind to
// MatcherOptions; SIGINT/SIGTERM ask for a clean stop (threads stopped, database saved, DDS
// entities deleted, exit 0). Exit 1 when it cannot start or the final save fails, 2 on bad usage.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <set>
#include <string>

#include "decision_flags.h"
#include "matcher_options.h"
#include "matcher_service.h"
#include "util/check.h"
#include "util/flags.h"

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free atomics");

void OnSignal(int) { g_interrupted = true; }

const char* kUsage =
    "usage: vpr-matcher --vocab FILE [--database FILE] [flags]\n"
    "  Serves a reference database over DDS: enrols REFERENCE descriptors, answers QUERY descriptors\n"
    "  with their best matches, runs commands (save, ping) and publishes its status.\n"
    "  --vocab FILE            vocabulary file; every descriptor must come from it (id, V, K)\n"
    "  --database FILE         snapshot: loaded at start if it exists (refused if damaged or of another\n"
    "                          vocabulary), saved on the 'save' command and at clean shutdown; locked\n"
    "                          (FILE.lock) so that no second matcher serves it\n"
    "  --salvage               start even when FILE.journal is damaged in the middle: copy it aside,\n"
    "                          keep every intact record, report what was lost (docs/formats.md)\n"
    "  --domain N              DDS domain id (default 0)\n"
    "  --dds-profiles FILE     Fast DDS XML profiles (default $VPR_DDS_PROFILES, else deploy/dds/loopback.xml)\n"
    "  --dds-profile NAME      participant profile in that file (default loopback)\n"
    "  --security DIR          DDS-Security credentials folder (default $VPR_DDS_SECURITY; docs/security.md)\n"
    "  --id NAME               matcher id in answers and status (default vpr-matcher)\n"
    "  --top-k K               matches per query when the query asks for 0 (default 10)\n"
    "  --status-period-ms MS   status publication period (default 1000)\n"
    "  --threads N             query worker threads (default 2)\n"
    "  --search-threads N      threads one search may use, 0 = all cores (default 1)\n"
    "  --half-precision        store the references' values as binary16: half the memory and the bytes\n"
    "                          a query reads; scores change by the rounding only (docs/scoring.md)\n"
    "  --latency-window N      requests the status latency percentiles cover (default 1000)\n"
    "  --shards N              the references are split over N matchers (default 1: unsharded)\n"
    "  --shard-index I         this matcher's shard, in [0, N) (default 0); each shard needs its own\n"
    "                          --database; enrolments of other shards are ignored (docs/dds.md, Sharding)\n"
    "  --metrics-port P        serve Prometheus metrics on http://BIND:P/metrics (default 0: off)\n"
    "  --metrics-bind ADDR     address the metrics listen on (default 127.0.0.1; 0.0.0.0 = every interface)\n"
    " decisions (docs/dds.md, Decisions):\n";

vpr::matcher::MatcherOptions ParseOptions(const vpr::Flags& flags) {
  std::set<std::string> known = {"help",          "vocab",          "database",       "domain",
                                 "dds-profiles",  "dds-profile",    "security",       "id",
                                 "top-k",         "status-period-ms", "threads",      "search-threads",
                                 "half-precision", "latency-window", "shards",        "shard-index",
                                 "metrics-port",  "metrics-bind",   "salvage"};
  for (const char* const* name = vpr::matcher::kDecisionFlagNames; *name; ++name) known.insert(*name);
  flags.AllowOnly(known);
  VPR_CHECK(flags.positional().empty(), "unexpected argument '", flags.positional().front(), "' (see --help)");
  vpr::matcher::MatcherOptions o;
  o.vocabulary_path = flags.Required("vocab");
  o.database_path = flags.String("database", o.database_path);
  o.salvage = flags.Bool("salvage");
  o.dds.domain = flags.Int("domain", o.dds.domain);
  o.dds.profiles_file = flags.String("dds-profiles", o.dds.profiles_file);
  o.dds.profile = flags.String("dds-profile", o.dds.profile);
  o.dds.security_dir = flags.String("security", o.dds.security_dir);
  o.matcher_id = flags.String("id", o.matcher_id);
  o.top_k = flags.Int("top-k", o.top_k);
  o.status_period_ms = flags.Int("status-period-ms", o.status_period_ms);
  o.threads = flags.Int("threads", o.threads);
  o.search_threads = flags.Int("search-threads", o.search_threads);
  o.half_precision = flags.Bool("half-precision");
  o.latency_window = flags.Int("latency-window", o.latency_window);
  o.metrics.port = flags.Int("metrics-port", o.metrics.port);
  o.metrics.bind = flags.String("metrics-bind", o.metrics.bind);
  const int shards = flags.Int("shards", static_cast<int>(o.shard.count));
  const int shard_index = flags.Int("shard-index", static_cast<int>(o.shard.index));
  VPR_CHECK(shards >= 1, "--shards must be in [1, ", vpr::matcher::kMaxShards, "], got ", shards);
  VPR_CHECK(shard_index >= 0, "--shard-index must be in [0, --shards), got ", shard_index);
  o.shard = {static_cast<uint32_t>(shard_index), static_cast<uint32_t>(shards)};
  o.decision = vpr::matcher::DecisionOptionsFromFlags(flags, o.shard);
  o.Check();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  vpr::matcher::MatcherOptions options;
  try {
    const vpr::Flags flags(argc, argv, 1, {"help", "half-precision", "salvage"});
    if (flags.Has("help")) {
      std::printf("%s%s", kUsage, vpr::matcher::kDecisionFlagsHelp);
      return 0;
    }
    options = ParseOptions(flags);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr-matcher: %s\n\n%s%s", e.what(), kUsage, vpr::matcher::kDecisionFlagsHelp);
    return 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    vpr::matcher::MatcherService service(options);
    service.run(&g_interrupted);
  } catch (const std::exception& e) {
    // A database file that could not be loaded is left exactly as it was: saving needs a started service.
    std::fprintf(stderr, "vpr-matcher: error: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "vpr-matcher %s: stopped\n", options.matcher_id.c_str());
  return 0;
}
