#include "request_handler.h"

#include "answer_wire.h"
#include "client/decode_guard.h"
#include "dds/command_wire.h"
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
}

vpr::msg::Answer RequestHandler::Begin(const std::string& client_id, uint64_t sequence_number) const {
  return AnswerTo(client_id, sequence_number, options_.matcher_id, database_.size(), options_.new_place_threshold,
                  options_.shard);
}

bool RequestHandler::IsMine(const vpr::msg::Descriptor& request) {
  if (request.role() == vpr::msg::ROLE_QUERY) return true;
  if (options_.shard.Owns(request.source(), request.frame())) return true;
  ++not_mine_;
  return false;
}

vpr::msg::Answer RequestHandler::Refuse(vpr::msg::Answer answer, const std::string& who, const std::string& reason,
                                        const std::string& kind) {
  ++rejected_;
  if (options_.on_rejected) options_.on_rejected(kind);
  // A client that keeps sending the same bad request is one line per 10 s, with the count.
  options_.log->WriteRepeated(LogLevel::kWarn, "rejected|" + answer.client_id() + "|" + reason,
                              "rejected " + who + ": " + reason);
  SetError(answer, reason);
  return answer;
}

vpr::msg::Answer RequestHandler::HandleDescriptor(vpr::msg::Descriptor& request, Clock::time_point received) {
  vpr::msg::Answer answer = Begin(request.client_id(), request.sequence_number());
  const RequestStatus status = ValidateDescriptor(request, vocabulary_);
  if (!status.ok()) {
    answer = Refuse(std::move(answer), DescribeRequest(request), status.reason, status.kind);
  } else {
    try {
      if (request.role() == vpr::msg::ROLE_REFERENCE) {
        Enrol(request, answer);
      } else {
        Query(request, answer);
      }
    } catch (const Error& e) {
      // The database's own checks: validation above should have caught everything, so say so.
      answer = Refuse(std::move(answer), DescribeRequest(request), std::string("database refused it: ") + e.what(),
                      "database");
    }
  }
  answer.match_ms(MillisecondsSince(received));
  return answer;
}

void RequestHandler::Enrol(vpr::msg::Descriptor& request, vpr::msg::Answer& answer) {
  Mutation m;
  m.kind = Mutation::Kind::kAdd;
  m.info = ReferenceInfoOf(request);
  m.descriptor = TakeDescriptor(request);
  const ReferenceId id = writer_.Apply(std::move(m)).id;
  ++enrolments_;
  SetEnrolled(answer, options_.shard.GlobalId(id));
  answer.database_size(database_.size());
}

std::vector<vpr::msg::Answer> RequestHandler::HandleEnrolments(std::vector<ReceivedDescriptor>& requests) {
  std::vector<vpr::msg::Answer> answers(requests.size());
  std::vector<size_t> accepted;  // indices into requests, in order
  std::vector<ReferenceInfo> infos;
  std::vector<VladDescriptor> descriptors;
  for (size_t i = 0; i < requests.size(); ++i) {
    vpr::msg::Descriptor& r = requests[i].request;
    if (r.role() != vpr::msg::ROLE_REFERENCE || !ValidateDescriptor(r, vocabulary_).ok()) {
      answers[i] = HandleDescriptor(r, requests[i].received);  // refused, with the reason
      continue;
    }
    infos.push_back(ReferenceInfoOf(r));
    descriptors.push_back(TakeDescriptor(r));
    accepted.push_back(i);
  }
  if (!accepted.empty()) {
    std::vector<ReferenceId> ids;
    std::string failure;
    try {
      ids = writer_.AddAll(infos, descriptors);
    } catch (const Error& e) {
      failure = std::string("database refused it: ") + e.what();
    }
    const uint64_t size = database_.size();
    for (size_t j = 0; j < accepted.size(); ++j) {
      const size_t i = accepted[j];
      vpr::msg::Answer& a = answers[i];
      a = Begin(requests[i].request.client_id(), requests[i].request.sequence_number());
      if (!failure.empty()) {
        a = Refuse(std::move(a), DescribeRequest(requests[i].request), failure, "database");
      } else {
        SetEnrolled(a, options_.shard.GlobalId(ids[j]));
        a.database_size(size);
        ++enrolments_;
      }
      a.match_ms(MillisecondsSince(requests[i].received));
    }
  }
  return answers;
}

void RequestHandler::Query(vpr::msg::Descriptor& request, vpr::msg::Answer& answer) {
  SearchParams params;
  params.k = request.top_k() == 0 ? options_.default_top_k : static_cast<int>(request.top_k());
  params.include_sources = request.include_sources();
  params.exclude_sources = request.exclude_sources();
  params.recent.source = request.source();
  params.recent.frame = request.frame();
  params.recent.stamp_ns = StampNs(request);
  params.recent.last_frames = request.exclude_recent_frames();
  params.recent.age_ns = request.exclude_recent_ns();
  const VladDescriptor query = TakeDescriptor(request);
  const std::vector<Match> matches = database_.Search(query, params);
  SetMatches(answer, matches, database_, options_.shard, params.k);
  ++queries_;
}

vpr::msg::Answer RequestHandler::HandleCommand(const vpr::msg::Command& request, Clock::time_point received) {
  vpr::msg::Answer answer = Begin(request.client_id(), request.sequence_number());
  const std::string who = "command '" + request.command() + "' from client '" + request.client_id() +
                          "' (sequence " + std::to_string(request.sequence_number()) + ")";
  if (request.command() == "ping") {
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
  } else if (request.command() == client::kUndecodableCommand) {
    answer = Refuse(std::move(answer), "a command from client '" + request.client_id() + "'",
                    "the sample could not be decoded (truncated, or written with another version of Command.idl)",
                    "undecodable");
  } else {
    answer = Refuse(std::move(answer), who, "unknown command '" + request.command() + "' (known: save, ping, remove, remove_source)",
                    "command");
  }
  answer.match_ms(MillisecondsSince(received));
  return answer;
}

vpr::msg::Answer RequestHandler::Remove(const vpr::msg::Command& request, vpr::msg::Answer answer,
                                        const std::string& who) {
  Mutation m;
  if (request.command() == "remove") {
    const std::optional<ReferenceId> id = dds::ParseReferenceId(request.argument());
    if (!id)
      return Refuse(std::move(answer), who, "'" + request.argument() + "' is not a reference id (a decimal number above 0)",
                    "command");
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
  return c;
}

}  // namespace vpr::matcher
