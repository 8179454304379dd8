#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "util/check.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

int Status(const MatcherConnection& connection) {
  const client::ClientOptions& o = connection.client;
  client::MatcherClient c(o);
  const client::Millis timeout = connection.timeout();
  c.LatestStatus(timeout);  // throws "no matcher status ..." when there is none
  // Then every shard the statuses name (or --shards), for at most the same timeout.
  auto shard_count = [&](const std::vector<vpr::msg::MatcherStatus>& all) {
    uint32_t n = o.shards;
    for (const auto& s : all) n = std::max(n, s.shard_count());
    return std::max<uint32_t>(n, 1);
  };
  auto shards_seen = [&](const std::vector<vpr::msg::MatcherStatus>& all) {
    std::set<uint32_t> seen;
    for (const auto& s : all) seen.insert(s.shard_index());
    return seen;
  };
  std::vector<vpr::msg::MatcherStatus> all;
  try {
    all = c.WaitForStatuses(
        [&](const std::vector<vpr::msg::MatcherStatus>& s) { return shards_seen(s).size() >= shard_count(s); },
        timeout);
  } catch (const Error&) {
    all = c.Statuses();  // some shard is silent: print the others, and say so below
  }
  uint64_t total = 0;
  for (const vpr::msg::MatcherStatus& s : all) {
    total += s.database_size();
    std::printf(
        "matcher %s shard %u of %u: vocabulary %s (V=%u, K=%u), database_size %llu, queries %llu, "
        "enrolments %llu, not_mine %llu, rejected %llu, latency_ms p50 %.3f p90 %.3f p99 %.3f, uptime_ms %llu\n",
        s.matcher_id().c_str(), s.shard_index(), std::max<uint32_t>(1, s.shard_count()), s.vocabulary_id().c_str(),
        s.num_words(), s.dim(), static_cast<unsigned long long>(s.database_size()),
        static_cast<unsigned long long>(s.queries()), static_cast<unsigned long long>(s.enrolments()),
        static_cast<unsigned long long>(s.not_mine()), static_cast<unsigned long long>(s.rejected()),
        s.latency_p50_ms(), s.latency_p90_ms(), s.latency_p99_ms(), static_cast<unsigned long long>(s.uptime_ms()));
  }
  const uint32_t n = shard_count(all);
  if (n > 1 || all.size() > 1) {
    const std::set<uint32_t> seen = shards_seen(all);
    std::printf("total: %llu references in %zu of %u shards\n", static_cast<unsigned long long>(total), seen.size(), n);
    std::string missing;
    for (uint32_t i = 0; i < n; ++i)
      if (!seen.count(i)) missing += (missing.empty() ? "" : ",") + std::to_string(i);
    if (!missing.empty())
      std::printf("missing: shards %s sent no status within %lld ms\n", missing.c_str(),
                  static_cast<long long>(timeout.count()));
  }
  return 0;
}

}  // namespace

void AddStatusCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "status", "print the latest status of every vpr-matcher on the domain");
  Explain(app, 
      "Prints the latest status of every vpr-matcher (every shard) on the domain, one line each, "
      "waiting up to --timeout-ms for all shards to report. A matcher publishes its status every "
      "--status-period-ms (default 1000): the counts may be that much behind (uptime_ms says when "
      "the status was taken).");
  auto connection = std::make_shared<MatcherConnection>();
  connection->Bind(*app);
  commands.push_back({app, [connection] { return Status(*connection); }});
}

}  // namespace vpr::cli
