// `vpr enrol | query | status | save`: the DDS subcommands of the vpr command line, talking to a
// running vpr-matcher through MatcherClient (common/cli declares them; this file is compiled into
// the vpr binary by matcher/CMakeLists.txt, so common/ stays free of DDS).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "dds/command_wire.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
#include "matcher_client.h"
#include "rerank/region_code.h"
#include "util/check.h"

namespace vpr::cli {

namespace {

const char* kDdsFlagsHelp =
    "  --domain N          DDS domain id of the matcher (default 0)\n"
    "  --dds-profiles FILE Fast DDS XML profiles (default $VPR_DDS_PROFILES, else deploy/dds/loopback.xml)\n"
    "  --dds-profile NAME  participant profile (default loopback)\n"
    "  --security DIR      DDS-Security credentials folder (default $VPR_DDS_SECURITY; docs/security.md)\n"
    "  --timeout-ms MS     how long to wait for the matcher, per request (default 5000)\n"
    "  --shards N          the matcher is split into N shards: wait for all N (default: as the answers say)\n";
const std::set<std::string> kDdsFlags = {"help", "domain", "dds-profiles", "dds-profile", "security", "timeout-ms",
                                         "shards"};

std::set<std::string> With(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

client::Millis TimeoutFromFlags(const Flags& flags) {
  const int ms = flags.Int("timeout-ms", 5000);
  VPR_CHECK(ms > 0, "--timeout-ms must be positive, got ", ms);
  return client::Millis(ms);
}

client::ClientOptions ClientOptionsFromFlags(const Flags& flags, const std::string& vocabulary_id,
                                             std::vector<client::RequestTopic> topics) {
  client::ClientOptions o;
  o.topics = std::move(topics);
  o.dds.domain = flags.Int("domain", o.dds.domain);
  o.dds.profiles_file = flags.String("dds-profiles", o.dds.profiles_file);
  o.dds.profile = flags.String("dds-profile", o.dds.profile);
  o.dds.security_dir = flags.String("security", o.dds.security_dir);
  o.vocabulary_id = vocabulary_id;
  o.name = "vpr-cli";
  const int shards = flags.Int("shards", 0);
  VPR_CHECK(shards >= 0, "--shards must be >= 1 (or 0: as the answers say), got ", shards);
  o.shards = static_cast<uint32_t>(shards);
  return o;
}

std::string ShardList(const std::vector<uint32_t>& shards) {
  std::string s;
  for (uint32_t i : shards) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s.empty() ? "none" : s;
}

// A connected client: throws the no-matcher error when no shard completes the handshake within the
// timeout; goes on with a warning when only some do (their answers will be partial).
// `topics`: the request topics the command writes (and so the rights it needs).
std::unique_ptr<client::MatcherClient> Connect(const Flags& flags, const std::string& vocabulary_id,
                                               client::RequestTopic topic) {
  const client::ClientOptions o = ClientOptionsFromFlags(flags, vocabulary_id, {topic});
  auto c = std::make_unique<client::MatcherClient>(o);
  const client::Millis timeout = TimeoutFromFlags(flags);
  const client::ShardsReady ready = c->Handshake(timeout);
  if (ready.ready.empty()) throw Error(client::NoMatcherMessage(o.dds, timeout));
  if (!ready.complete())
    std::fprintf(stderr, "vpr: only shards %s of %u answered within %lld ms; answers will be partial\n",
                 ShardList(ready.ready).c_str(), ready.shard_count, static_cast<long long>(timeout.count()));
  return c;
}

// Descriptors to send, from a descriptor file (vpr encode) or encoded here from images.
struct Inputs {
  std::string vocabulary_id;
  std::vector<std::string> names;
  std::vector<VladDescriptor> descriptors;
  std::vector<RegionSignature> signatures;  // parallel to descriptors, or empty (a file without them)
  std::string origin;  // folder or file name: the default source
  // The signature sent with descriptor i (none when the input has none).
  RegionSignature SignatureOf(size_t i) const { return i < signatures.size() ? signatures[i] : RegionSignature{}; }
};

Inputs LoadInputs(const Flags& flags, bool allow_single_image) {
  Inputs in;
  const int given = flags.Has("descriptors") + flags.Has("images") + (allow_single_image && flags.Has("image"));
  VPR_CHECK(given == 1, "give exactly one of --descriptors FILE, --images DIR", allow_single_image ? ", --image FILE" : "");
  if (flags.Has("descriptors")) {
    const std::string path = flags.Required("descriptors");
    DescriptorSet set = ReadDescriptorSet(path);
    in.vocabulary_id = set.vocabulary_id;
    in.names = std::move(set.names);
    in.descriptors = std::move(set.descriptors);
    in.origin = std::filesystem::path(path).stem().string();
    // The matcher re-ranks with the signatures; a file without them (or of another region code) is
    // sent without, ranked by cosine.
    if (!set.signatures.empty() && set.region_code == kRegionCodeName) {
      in.signatures = std::move(set.signatures);
    } else {
      std::fprintf(stderr, "vpr: '%s' %s: sent without, re-ranking unavailable for them (re-encode with vpr encode)\n",
                   path.c_str(),
                   set.signatures.empty() ? "holds no region signatures"
                                          : ("holds region signatures of code '" + set.region_code + "', not '" +
                                             kRegionCodeName + "'").c_str());
    }
    return in;
  }
  const LoadedVocabulary lv = LoadVocabularyAndModel(flags);
  std::vector<std::string> images;
  if (flags.Has("images")) {
    images = ListImages(flags.Required("images"));
    in.origin = std::filesystem::path(flags.Required("images")).lexically_normal().filename().string();
    if (in.origin.empty()) in.origin = std::filesystem::path(flags.Required("images")).parent_path().filename().string();
  } else {
    images = {flags.Required("image")};
    in.origin = "image";
  }
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, VladOptionsFromFlags(flags));
  in.descriptors =
      EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsFromFlags(flags, "encode"), nullptr,
                   &in.signatures);
  in.vocabulary_id = lv.vocabulary.id();
  for (const auto& p : images) in.names.push_back(BaseName(p));
  return in;
}

const std::set<std::string> kInputFlags = {"descriptors", "images", "vocab", "model", "norm", "power", "threads",
                                           "max-pixels"};

}  // namespace

int RunEnrol(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help", "allow-duplicate"});
  if (flags.Has("help")) {
    std::printf("usage: vpr enrol (--descriptors FILE | --images DIR --vocab FILE) [--source NAME] [flags]\n"
                "  Enrols every descriptor as a reference of a running vpr-matcher (frame = position in the\n"
                "  file or folder, metadata = image name).\n"
                "  --descriptors FILE  descriptor file made by vpr encode\n"
                "  --images DIR        image folder, encoded here with the encoder flags below\n"
                "  --source NAME       source (robot/camera) of the references (default: folder or file name)\n"
                "  --allow-duplicate   enrol even references whose (source, frame) is already stored (default:\n"
                "                      a repeat is answered with the stored reference's id, so a retry is safe)\n%s%s",
                kDdsFlagsHelp, kEncoderFlagsHelp);
    return 0;
  }
  flags.AllowOnly(With(With(kDdsFlags, kInputFlags), {"source", "allow-duplicate"}));
  const Inputs in = LoadInputs(flags, false);
  const std::string source = flags.String("source", in.origin);
  const bool allow_duplicate = flags.Bool("allow-duplicate");
  const client::Millis timeout = TimeoutFromFlags(flags);
  auto c = Connect(flags, in.vocabulary_id, client::RequestTopic::kEnrolments);
  // Streamed: up to kWindow requests in flight, answers collected in order.
  constexpr size_t kWindow = 64;
  std::vector<uint64_t> sequence(in.descriptors.size());
  vpr_msgs::msg::Answer last;
  ReferenceId first_id = 0;
  size_t duplicates = 0;
  std::map<std::pair<uint32_t, std::string>, std::pair<size_t, uint64_t>> per_shard;  // -> (enrolled, db size)
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  for (size_t i = 0, collected = 0; collected < in.descriptors.size();) {
    if (i < in.descriptors.size() && i - collected < kWindow) {
      client::ReferenceFields f;
      f.source = source;
      f.frame = static_cast<int64_t>(i);
      f.stamp_ns = now_ns;
      f.frame_id = in.names[i];
      f.metadata = in.names[i];
      f.allow_duplicate = allow_duplicate;
      f.regions = in.SignatureOf(i);
      sequence[i] = c->SendEnrol(in.descriptors[i], f, timeout);
      ++i;
      continue;
    }
    last = c->WaitAnswer(sequence[collected], timeout);
    try {
      client::CheckAnswer(last, vpr_msgs::msg::ANSWER_ENROLLED);
    } catch (const Error& e) {
      Fail(in.names[collected], ": ", e.what());
    }
    if (collected == 0) first_id = last.reference_id();
    duplicates += last.duplicate();
    auto& shard = per_shard[{last.shard_index(), last.matcher_id()}];
    ++shard.first;
    shard.second = last.database_size();
    ++collected;
  }
  // A repeat of a stored (source, frame) is not stored again: the matcher answers with its id.
  const std::string repeats =
      duplicates == 0 ? ""
                      : "; " + std::to_string(duplicates) +
                            " were already stored (answered with their existing ids, nothing added)";
  if (per_shard.size() <= 1 && last.shard_count() <= 1) {
    std::printf("enrolled %zu references as source '%s' into matcher '%s' (ids %llu..%llu)%s; database size %llu\n",
                in.descriptors.size(), source.c_str(), last.matcher_id().c_str(),
                static_cast<unsigned long long>(first_id), static_cast<unsigned long long>(last.reference_id()),
                repeats.c_str(), static_cast<unsigned long long>(last.database_size()));
    return 0;
  }
  // Sharded: each reference went to the shard that owns it (docs/dds.md, "Sharding").
  std::printf("enrolled %zu references as source '%s' into %u shards%s:\n", in.descriptors.size(), source.c_str(),
              last.shard_count(), repeats.c_str());
  for (const auto& [key, counts] : per_shard)
    std::printf("  shard %u matcher '%s': %zu enrolled, database size %llu\n", key.first, key.second.c_str(),
                counts.first, static_cast<unsigned long long>(counts.second));
  return 0;
}

int RunQuery(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr query (--descriptors FILE | --images DIR | --image FILE) [--vocab FILE] [flags]\n"
                "  Asks a running vpr-matcher for the best references of each query and prints them.\n"
                "  --k K               matches printed per query (default 1)\n"
                "  --include-source S  only references of source S (repeatable)\n"
                "  --exclude-source S  never references of source S (repeatable)\n"
                "  --source NAME       the queries' own source (robot/camera); query i is its frame i\n"
                "  --exclude-recent-frames M   leave out the source's own references among its last M frames\n"
                "                      before each query's frame (loop closure; needs --source)\n"
                "  --exclude-recent-seconds S  leave out the source's own references younger than S seconds\n"
                "  With shards, every shard answers and the answers are merged; a query some shard did not\n"
                "  answer within --timeout-ms is printed with a 'partial' line naming them.\n%s%s",
                kDdsFlagsHelp, kEncoderFlagsHelp);
    return 0;
  }
  flags.AllowOnly(With(With(kDdsFlags, kInputFlags), {"image", "k", "include-source", "exclude-source", "source",
                                                     "exclude-recent-frames", "exclude-recent-seconds"}));
  const Inputs in = LoadInputs(flags, true);
  client::QueryOptions o;
  o.k = flags.Int("k", 1);
  VPR_CHECK(o.k >= 1, "--k must be at least 1, got ", o.k);
  o.include_sources = flags.All("include-source");
  o.exclude_sources = flags.All("exclude-source");
  const std::string source = flags.String("source", "");
  o.exclude_recent_frames = flags.Int("exclude-recent-frames", 0);
  VPR_CHECK(o.exclude_recent_frames >= 0, "--exclude-recent-frames must be >= 0, got ", o.exclude_recent_frames);
  const double recent_seconds = flags.Double("exclude-recent-seconds", 0.0);
  VPR_CHECK(recent_seconds >= 0 && recent_seconds < 9e9, "--exclude-recent-seconds must be in [0, 9e9), got ",
            recent_seconds);
  o.exclude_recent_ns = static_cast<int64_t>(recent_seconds * 1e9);
  VPR_CHECK((o.exclude_recent_frames == 0 && o.exclude_recent_ns == 0) || !source.empty(),
            "--exclude-recent-frames and --exclude-recent-seconds need --source (whose recent frames to leave out)");
  const client::Millis timeout = TimeoutFromFlags(flags);
  auto c = Connect(flags, in.vocabulary_id, client::RequestTopic::kQueries);
  int known = 0;
  size_t partial = 0;
  double total_round_trip_ms = 0;
  for (size_t i = 0; i < in.descriptors.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    client::QueryAnswer a;
    try {
      const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch()).count();
      client::ReferenceFields f;
      f.source = source;
      f.frame = static_cast<int64_t>(i);
      f.stamp_ns = now_ns;
      f.frame_id = in.names[i];
      f.regions = in.SignatureOf(i);
      a = c->Query(in.descriptors[i], o, timeout, f);
    } catch (const Error& e) {
      Fail(in.names[i], ": ", e.what());
    }
    const double round_trip_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_round_trip_ms += round_trip_ms;
    known += a.known_place;
    if (a.partial) {
      ++partial;
      std::printf("%s: partial: shards %s of %u answered (%s)\n", in.names[i].c_str(),
                  ShardList(a.shards_answered).c_str(), a.shard_count, a.error.c_str());
    }
    if (a.matches.empty()) {
      std::printf("%s: no reference (database size %llu) -> new place\n", in.names[i].c_str(),
                  static_cast<unsigned long long>(a.database_size));
      continue;
    }
    for (size_t r = 0; r < a.matches.size(); ++r) {
      const client::MatchInfo& m = a.matches[r];
      const std::string lead = r == 0 ? in.names[i] + ": best" : "    #" + std::to_string(r + 1);
      std::printf("%s reference %llu (source '%s' frame %lld, %s) score %.4f (cosine %.4f, %u inliers)", lead.c_str(),
                  static_cast<unsigned long long>(m.reference_id), m.source.c_str(), static_cast<long long>(m.frame),
                  m.metadata.c_str(), m.score, m.cosine, m.inliers);
      if (r == 0) {
        std::printf(" -> %s (%s %.4f %s %.4f) [match %.2f ms, round trip %.2f ms]\n",
                    a.known_place ? "known place" : "new place", a.decided_on.c_str(), a.decision_value,
                    a.known_place ? ">=" : "<", a.threshold, a.match_ms, round_trip_ms);
        std::printf("    margin %.4f%s", a.margin, a.reranked ? ", re-ranked" : ", not re-ranked");
        if (a.sequence_valid)
          std::printf("; sequence of %u: reference %llu (source '%s' frame %lld) score %.4f margin %.4f",
                      a.sequence_length, static_cast<unsigned long long>(a.sequence_reference_id),
                      a.sequence_reference_source.c_str(), static_cast<long long>(a.sequence_reference_frame),
                      a.sequence_score, a.sequence_margin);
      }
      std::printf("\n");
    }
  }
  std::printf("%zu queries: %d known places, %zu new; mean round trip %.2f ms\n", in.descriptors.size(), known,
              in.descriptors.size() - known, in.descriptors.empty() ? 0.0 : total_round_trip_ms / in.descriptors.size());
  if (partial > 0) std::printf("%zu partial answers (some shard did not answer)\n", partial);
  return 0;
}

int RunStatus(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr status [--listen-ms MS] [flags]\n"
                "  Prints the latest status of every vpr-matcher heard on the domain (every shard, and every\n"
                "  participant: two matchers answering for one shard are both printed, with a warning), then\n"
                "  every vpr-extractor that publishes its status. Waits up to --timeout-ms for all shards to\n"
                "  report, then listens --listen-ms more (default 1000) for further matchers and extractors.\n"
                "  A matcher publishes its status every --status-period-ms (default 1000): the counts may be\n"
                "  that much behind (uptime_ms says when the status was taken).\n%s",
                kDdsFlagsHelp);
    return 0;
  }
  flags.AllowOnly(With(kDdsFlags, {"listen-ms"}));
  client::ClientOptions o = ClientOptionsFromFlags(flags, "", {});
  o.answers = false;  // reads status only: an observer's rights suffice (docs/security.md)
  o.extractor_status = true;
  client::MatcherClient c(o);
  const client::Millis timeout = TimeoutFromFlags(flags);
  const int listen_ms = flags.Int("listen-ms", 1000);
  VPR_CHECK(listen_ms >= 0, "--listen-ms must be >= 0, got ", listen_ms);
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
                      client::Millis(listen_ms));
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
                static_cast<unsigned long long>(s.refused_participants()), s.latency_p50_ms(), s.latency_p90_ms(), s.latency_p99_ms(),
                static_cast<unsigned long long>(s.journal_bytes()), static_cast<unsigned long long>(s.uptime_ms()));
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

int RunSave(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr save [flags]\n  Asks a running vpr-matcher (every shard) to write its database file now.\n%s",
                kDdsFlagsHelp);
    return 0;
  }
  flags.AllowOnly(kDdsFlags);
  const client::Millis timeout = TimeoutFromFlags(flags);
  auto c = Connect(flags, "", client::RequestTopic::kCommands);
  client::Collected all = c->WaitAnswers(c->SendCommand("save", "", timeout), timeout);
  client::CheckCommandAnswers(all, timeout);  // throws on any refusal, or a shard that did not answer
  std::sort(all.answers.begin(), all.answers.end(),
            [](const vpr_msgs::msg::Answer& a, const vpr_msgs::msg::Answer& b) { return a.shard_index() < b.shard_index(); });
  for (const vpr_msgs::msg::Answer& a : all.answers)
    std::printf("matcher '%s' saved its database (%llu references)\n", a.matcher_id().c_str(),
                static_cast<unsigned long long>(a.database_size()));
  return 0;
}

int RunRemove(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("usage: vpr remove (--id N | --source NAME)... [flags]\n"
                "  Removes references from a running vpr-matcher (every shard), journalled before it answers.\n"
                "  --id N         the reference with this id (as enrolment and queries report it; repeatable)\n"
                "  --source NAME  every reference of this source, e.g. a robot's outdated run (repeatable)\n"
                "  Exit code 1 when some --id named no reference (the others are still removed).\n%s",
                kDdsFlagsHelp);
    return 0;
  }
  flags.AllowOnly(With(kDdsFlags, {"id", "source"}));
  const std::vector<std::string> ids = flags.All("id"), sources = flags.All("source");
  VPR_CHECK(!ids.empty() || !sources.empty(), "nothing to remove: give --id N or --source NAME (see --help)");
  std::vector<ReferenceId> parsed;
  for (const std::string& text : ids) {
    const std::optional<uint64_t> id = dds::ParseReferenceId(text);
    VPR_CHECK(id.has_value(), "--id '", text, "' is not a reference id (a decimal number above 0)");
    parsed.push_back(*id);
  }
  for (const std::string& source : sources) VPR_CHECK(!source.empty(), "--source needs a name");
  const client::Millis timeout = TimeoutFromFlags(flags);
  auto c = Connect(flags, "", client::RequestTopic::kCommands);
  int not_found = 0;
  for (const ReferenceId id : parsed) {
    const vpr_msgs::msg::Answer a = c->Command("remove", timeout, std::to_string(id));
    if (a.removed() == 0) ++not_found;
    std::printf("reference %llu: %s; database size %llu\n", static_cast<unsigned long long>(id),
                a.removed() > 0 ? "removed" : "no such reference", static_cast<unsigned long long>(a.database_size()));
  }
  for (const std::string& source : sources) {
    const vpr_msgs::msg::Answer a = c->Command("remove_source", timeout, source);
    std::printf("source '%s': %llu references removed; database size %llu\n", source.c_str(),
                static_cast<unsigned long long>(a.removed()), static_cast<unsigned long long>(a.database_size()));
  }
  return not_found > 0 ? 1 : 0;
}

}  // namespace vpr::cli
