#include "request_handler.h"

#include "answer_wire.h"
#include "dds/command_wire.h"
#include "dds/decode_guard.h"
#include "dds/descriptor_wire.h"
#include "util/check.h"

namespace vpr::matcher {

float MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<float, std::milli>(Clock::now() - start).count();
}

RequestHandler::RequestHandler(VocabularyIdentity vocabulary, const ReferenceDatabase& database, DatabaseWriter& writer,
                               HandlerOptions options)
    : vocabulary_(std::move(vocabulary)), database_(database), writer_(writer), options_(std::move(options)) {
  options_.shard.Check();
  VPR_CHECK(options_.default_top_k >= 1 && static_cast<uint32_t>(options_.default_top_k) <= kMaxTopK,
            "default top-k must be in [1, ", kMaxTopK, "], got ", options_.default_top_k);
  if (options_.log == nullptr) options_.log = &ProcessLog();
  decider_ = std::make_unique<QueryDecider>(database_, options_.decision);
}

QueryDecider::Ticket RequestHandler::Admit(const vpr_msgs::msg::Descriptor& request) {
  if (dds::IsUndecodable(request) || request.kind() != vpr_msgs::msg::KIND_QUERY) return {};
  return decider_->Admit(request.source());
}

DeciderQuery RequestHandler::DeciderQueryOf(vpr_msgs::msg::Descriptor& request, SearchParams params) const {
  DeciderQuery q;
  q.regions = dds::FromWire(request.regions());
  q.source = request.source();
  q.frame = request.frame();
  q.stamp_ns = StampNs(request);
  q.params = std::move(params);
  q.descriptor = TakeDescriptor(request);
  return q;
}

void RequestHandler::NoteWithoutSignature(const DeciderAnswer& decision, const vpr_msgs::msg::Descriptor& request) {
  if (decision.without_signature == 0) return;
  uint64_t left_out = 0;
  if (!unavailable_log_.Allow(&left_out)) return;
  options_.log->Write(LogLevel::kWarn,
                      "re-ranking unavailable for " + std::to_string(decision.without_signature) + " of the " +
                          std::to_string(decision.list_size) + " references in the decision list of " +
                          DescribeRequest(request) +
                          ": they were enrolled without region signatures (older files or clients) and are ranked "
                          "by cosine" +
                          (left_out ? " (" + std::to_string(left_out) + " more such queries not logged)" : ""));
}

vpr_msgs::msg::Answer RequestHandler::Begin(const std::string& client_id, uint64_t sequence_number) const {
  return AnswerTo(client_id, sequence_number, options_.matcher_id, database_.size(), options_.decision.threshold,
                  options_.shard);
}

vpr_msgs::msg::Answer RequestHandler::Begin(const vpr_msgs::msg::Descriptor& request) const {
  vpr_msgs::msg::Answer a = Begin(request.client_id(), request.sequence_number());
  SetIdentity(a, request);
  return a;
}

bool RequestHandler::IsMine(const vpr_msgs::msg::Descriptor& request) {
  if (!dds::IsUndecodable(request) && (Searches(request) || request.kind() == vpr_msgs::msg::KIND_PING)) return true;
  if (options_.shard.Owns(request.source(), request.frame())) return true;
  ++not_mine_;
  return false;
}

vpr_msgs::msg::Answer RequestHandler::Refuse(vpr_msgs::msg::Answer answer, const std::string& who,
                                             const std::string& reason, const std::string& kind) {
  ++rejected_;
  if (options_.on_rejected) options_.on_rejected(kind);
  // A client that keeps sending the same bad request is one line per 10 s, with the count.
  options_.log->WriteRepeated(LogLevel::kWarn, "rejected|" + answer.client_id() + "|" + reason,
                              "rejected " + who + ": " + reason);
  SetError(answer, reason);
  return answer;
}

vpr_msgs::msg::Answer RequestHandler::RefuseDescriptor(const vpr_msgs::msg::Descriptor& request,
                                                       const std::string& reason, const std::string& kind) {
  vpr_msgs::msg::Answer answer = Begin(request);
  if (!dds::IsUndecodable(request)) return Refuse(std::move(answer), DescribeRequest(request), reason, kind);
  // A sample that broke a bound or did not decode: counted apart, and its log lines limited (a flood
  // of them is an attack or a broken peer, not a stream of requests to report one by one).
  ++refused_samples_;
  if (options_.on_rejected) options_.on_rejected("undecodable");
  uint64_t left_out = 0;
  if (refused_sample_log_.Allow(&left_out))
    options_.log->Write(LogLevel::kWarn, "refused a sample from client '" + request.client_id() + "' (sequence " +
                                             std::to_string(request.sequence_number()) + "): " + reason +
                                             (left_out ? " (" + std::to_string(left_out) +
                                                             " more refused samples not logged)"
                                                       : ""));
  SetError(answer, reason);
  return answer;
}

vpr_msgs::msg::Answer RequestHandler::HandlePing(const vpr_msgs::msg::Descriptor& request) {
  vpr_msgs::msg::Answer answer = Begin(request);
  SetDone(answer);
  return answer;
}

SearchParams RequestHandler::ParamsOf(const vpr_msgs::msg::Descriptor& request) const {
  SearchParams params;
  params.k = request.top_k() == 0 ? options_.default_top_k : static_cast<int>(request.top_k());
  params.include_sources = request.include_sources();
  params.exclude_sources = request.exclude_sources();
  params.recent.source = request.source();
  params.recent.frame = request.frame();
  params.recent.stamp_ns = StampNs(request);
  params.recent.last_frames = request.exclude_recent_frames();
  params.recent.age_ns = request.exclude_recent_ns();
  return params;
}

vpr_msgs::msg::Answer RequestHandler::HandleQuery(vpr_msgs::msg::Descriptor& request, Clock::time_point received,
                                                  QueryDecider::Ticket ticket) {
  vpr_msgs::msg::Answer answer;
  const RequestStatus status = ValidateDescriptor(request, vocabulary_);
  if (!status.ok()) {
    answer = RefuseDescriptor(request, status.reason, status.kind);
  } else if (request.kind() != vpr_msgs::msg::KIND_QUERY) {
    // The topics are the rights (docs/dds.md): a sample on the queries topic must not change the map.
    answer = RefuseDescriptor(request,
                              "an enrolment or map request on the queries topic (send it on the enrolments topic; "
                              "this one only asks)",
                              "topic");
  } else {
    answer = Begin(request);
    try {
      SearchParams params = ParamsOf(request);
      const int k = params.k;
      DeciderQuery query = DeciderQueryOf(request, std::move(params));
      const DeciderAnswer decision = ticket.valid() ? decider_->Decide(std::move(query), std::move(ticket))
                                                    : decider_->Decide(std::move(query));
      SetDecision(answer, decision, options_.shard, k);
      NoteWithoutSignature(decision, request);
      ++queries_;
    } catch (const Error& e) {
      // The database's own checks: validation above should have caught everything, so say so.
      answer = RefuseDescriptor(request, std::string("database refused it: ") + e.what(), "database");
    }
  }
  answer.match_ms(MillisecondsSince(received));
  return answer;
}

vpr_msgs::msg::Answer RequestHandler::HandleCommand(const vpr_msgs::msg::Command& request, Clock::time_point received) {
  vpr_msgs::msg::Answer answer = Begin(request.client_id(), request.sequence_number());
  const std::string who = "command '" + request.command() + "' from client '" + request.client_id() +
                          "' (sequence " + std::to_string(request.sequence_number()) + ")";
  if (dds::IsUndecodable(request)) {
    ++refused_samples_;
    if (options_.on_rejected) options_.on_rejected("undecodable");
    uint64_t left_out = 0;
    if (refused_sample_log_.Allow(&left_out))
      options_.log->Write(LogLevel::kWarn, "refused a command sample from client '" + request.client_id() +
                                               "': " + dds::UndecodableReason(request) +
                                               (left_out ? " (" + std::to_string(left_out) +
                                                               " more refused samples not logged)"
                                                         : ""));
    SetError(answer, "the sample could not be decoded: " + dds::UndecodableReason(request));
  } else if (request.command() == "ping") {
    SetDone(answer);
  } else if (request.command() == "save") {
    try {
      writer_.Save();
      SetDone(answer);
      options_.log->Write(LogLevel::kInfo,
                          "saved " + std::to_string(database_.size()) + " references to " + writer_.snapshot_path());
    } catch (const Error& e) {
      // Not the request's fault, so not counted as rejected; the operator gets the reason.
      options_.log->Write(LogLevel::kError, who + " failed: " + e.what());
      SetError(answer, e.what());
    }
  } else if (request.command() == "remove" || request.command() == "remove_source") {
    answer = Remove(request, std::move(answer), who);
  } else {
    answer = Refuse(std::move(answer), who,
                    "unknown command '" + request.command() + "' (known: save, ping, remove, remove_source)", "command");
  }
  answer.match_ms(MillisecondsSince(received));
  return answer;
}

vpr_msgs::msg::Answer RequestHandler::Remove(const vpr_msgs::msg::Command& request, vpr_msgs::msg::Answer answer,
                                             const std::string& who) {
  Mutation m;
  if (request.command() == "remove") {
    const std::optional<ReferenceId> id = dds::ParseReferenceId(request.argument());
    if (!id) {
      return Refuse(std::move(answer), who,
                    "'" + request.argument() + "' is not a reference id (a decimal number above 0)", "command");
    }
    m.kind = Mutation::Kind::kRemove;
    // Every shard hears the command; only the one whose id it is holds the reference.
    if (!options_.shard.IsGlobalIdMine(*id)) {
      SetRemoved(answer, 0);
      return answer;
    }
    m.info.id = options_.shard.LocalId(*id);
  } else {
    if (request.argument().empty())
      return Refuse(std::move(answer), who, "remove_source needs the source name as its argument", "command");
    if (request.argument().size() > kMaxSourceLength)
      return Refuse(std::move(answer), who,
                    "source name of " + std::to_string(request.argument().size()) + " bytes exceeds the limit of " +
                        std::to_string(kMaxSourceLength),
                    "limit");
    m.kind = Mutation::Kind::kRemoveSource;
    m.info.source = request.argument();
  }
  try {
    const size_t removed = writer_.Apply(std::move(m)).removed;
    SetRemoved(answer, removed);
    answer.database_size(database_.size());
    options_.log->Write(LogLevel::kInfo, request.command() + " '" + request.argument() +
                                             "': " + std::to_string(removed) + " removed, database size " +
                                             std::to_string(database_.size()) + " (client '" + request.client_id() +
                                             "', sequence " + std::to_string(request.sequence_number()) + ")");
  } catch (const Error& e) {
    // The journal could not be written: not the request's fault; nothing was removed.
    options_.log->Write(LogLevel::kError, who + " failed: " + e.what());
    SetError(answer, e.what());
  }
  return answer;
}

RequestCounters RequestHandler::counters() const {
  RequestCounters c;
  c.queries = queries_.load();
  c.enrolments = enrolments_.load();
  c.rejected = rejected_.load();
  c.not_mine = not_mine_.load();
  c.duplicates = duplicates_.load();
  c.refused_samples = refused_samples_.load();
  return c;
}

}  // namespace vpr::matcher
