#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "cli/commands.h"
#include "cli/dds_support.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::cli {

namespace {

// What `vpr status` is told.
struct StatusSettings {
  MatcherConnection connection;  // DDS flags, --timeout-ms, --shards
  int listen_ms = 1000;          // --listen-ms: after all shards reported, listen this much longer
};

int Status(const StatusSettings& settings) {
  client::ClientOptions o = settings.connection.client;
  o.answers = false;  // reads status only: an observer's rights suffice (docs/security.md)
  o.extractor_status = true;
  client::MatcherClient c(o);
  const client::Millis timeout = settings.connection.timeout();
  c.LatestStatus(timeout);  // throws "no matcher status ..." when there is none
  // Then every shard the statuses name (or --shards), for at most the same timeout.
  auto shard_count = [&](const std::vector<vpr_msgs::msg::MatcherStatus>& all) {
    uint32_t n = o.shards;
    for (const auto& s : all) n = std::max(n, s.shard_count());
    return std::max<uint32_t>(n, 1);
  };
  auto shards_seen = [&](const std::vector<vpr_msgs::msg::MatcherStatus>& all) {
    std::set<uint32_t> seen;
    for (const auto& s : all) seen.insert(s.shard_index());
    return seen;
  };
  try {
    c.WaitForStatuses(
        [&](const std::vector<vpr_msgs::msg::MatcherStatus>& s) { return shards_seen(s).size() >= shard_count(s); },
        timeout);
    // A second matcher on a shard, or an extractor, may report a moment after: listen a little more.
    c.WaitForStatuses([](const std::vector<vpr_msgs::msg::MatcherStatus>&) { return false; },
                      client::Millis(settings.listen_ms));
  } catch (const Error&) {
    // Some shard is silent, or the listening time is over: print what was heard.
  }
  const std::vector<client::HeardMatcher> all = c.MatcherStatuses();
  std::vector<vpr_msgs::msg::MatcherStatus> statuses;
  std::map<uint32_t, std::vector<const client::HeardMatcher*>> by_shard;
  uint64_t total = 0;
  for (const client::HeardMatcher& h : all) {
    const vpr_msgs::msg::MatcherStatus& s = h.status;
    statuses.push_back(s);
    by_shard[s.shard_index()].push_back(&h);
    total += s.database_size();
    std::printf("matcher %s shard %u of %u participant %s: vocabulary %s (V=%u, K=%u), database_size %llu, "
                "queries %llu, enrolments %llu, duplicates %llu, not_mine %llu, rejected %llu, refused_samples %llu, "
                "refused_participants %llu, latency_ms p50 %.3f p90 %.3f p99 %.3f, journal_bytes %llu, uptime_ms %llu\n",
                s.matcher_id().c_str(), s.shard_index(), std::max<uint32_t>(1, s.shard_count()), h.participant.c_str(),
                s.vocabulary_id().c_str(), s.num_words(), s.dim(), static_cast<unsigned long long>(s.database_size()),
                static_cast<unsigned long long>(s.queries()), static_cast<unsigned long long>(s.enrolments()),
                static_cast<unsigned long long>(s.duplicates()), static_cast<unsigned long long>(s.not_mine()),
                static_cast<unsigned long long>(s.rejected()), static_cast<unsigned long long>(s.refused_samples()),
                static_cast<unsigned long long>(s.refused_participants()), s.latency_p50_ms(), s.latency_p90_ms(),
                s.latency_p99_ms(), static_cast<unsigned long long>(s.journal_bytes()),
                static_cast<unsigned long long>(s.uptime_ms()));
  }
  // Two matchers for one shard both answer every request; a client keeps whichever answer comes first.
  for (const auto& [shard, heard] : by_shard) {
    if (heard.size() < 2) continue;
    std::string who;
    for (const client::HeardMatcher* h : heard)
      who += (who.empty() ? "" : ", ") + ("'" + h->status.matcher_id() + "' (participant " + h->participant + ")");
    std::printf("warning: %zu matchers answer as shard %u of %u: %s; clients take whichever answers first, so "
                "answers may come from either: stop the one that should not run, or give each its own --shard-index\n",
                heard.size(), shard, std::max<uint32_t>(1, heard.front()->status.shard_count()), who.c_str());
  }
  const uint32_t n = shard_count(statuses);
  if (n > 1 || all.size() > 1) {
    const std::set<uint32_t> seen = shards_seen(statuses);
    std::printf("total: %llu references in %zu of %u shards\n", static_cast<unsigned long long>(total), seen.size(), n);
    std::string missing;
    for (uint32_t i = 0; i < n; ++i)
      if (!seen.count(i)) missing += (missing.empty() ? "" : ",") + std::to_string(i);
    if (!missing.empty())
      std::printf("missing: shards %s sent no status within %lld ms\n", missing.c_str(),
                  static_cast<long long>(timeout.count()));
  }
  if (!c.extractor_status_refused().empty())
    std::printf("extractors: not read, these credentials do not grant extractor_status (%s)\n",
                c.extractor_status_refused().c_str());
  for (const client::HeardExtractor& h : c.ExtractorStatuses()) {
    const vpr_msgs::msg::ExtractorStatus& e = h.status;
    std::printf("extractor %s participant %s: %zu inputs, uptime_ms %llu\n", e.client_id().c_str(),
                h.participant.c_str(), e.inputs().size(), static_cast<unsigned long long>(e.uptime_ms()));
    for (const vpr_msgs::msg::InputStatus& in : e.inputs())
      std::printf("  %s (%s): received %llu, encoded %llu, published %llu, confirmed %llu, dropped %llu, lost %llu, "
                  "failed %llu, rejected %llu, %.2f Hz%s%s\n",
                  in.source().c_str(), in.role().c_str(), static_cast<unsigned long long>(in.received()),
                  static_cast<unsigned long long>(in.encoded()), static_cast<unsigned long long>(in.published()),
                  static_cast<unsigned long long>(in.confirmed()), static_cast<unsigned long long>(in.dropped()),
                  static_cast<unsigned long long>(in.lost()), static_cast<unsigned long long>(in.failed()),
                  static_cast<unsigned long long>(in.rejected()), in.rate_hz(),
                  in.last_error().empty() ? "" : ", last error: ", in.last_error().c_str());
  }
  return 0;
}

}  // namespace

void AddStatusCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app =
      AddCommand(vpr, "status", "print the latest status of every vpr-matcher and vpr-extractor on the domain");
  Explain(app,
      "Prints the latest status of every vpr-matcher heard on the domain (every shard, and every "
      "participant: two matchers answering for one shard are both printed, with a warning), then every "
      "vpr-extractor that publishes its status. Waits up to --timeout-ms for all shards to report, then "
      "listens --listen-ms more for further matchers and extractors. A matcher publishes its status every "
      "--status-period-ms (default 1000): the counts may be that much behind (uptime_ms says when the "
      "status was taken).");
  auto settings = std::make_shared<StatusSettings>();
  app->add_option("--listen-ms", settings->listen_ms,
                  "after all shards reported, listen this much longer for further matchers and extractors")
      ->type_name("MS")
      ->check(InRange(0, 3600 * 1000));
  settings->connection.Bind(*app);
  commands.push_back({app, [settings] { return Status(*settings); }});
}

}  // namespace vpr::cli
