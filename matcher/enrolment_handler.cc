// RequestHandler's enrolments: ENROL and MAP requests in arrival order, idempotency keys, and the
// batching of accepted enrolments into one journal write (request_handler.h).
#include <algorithm>
#include <map>

#include "answer_wire.h"
#include "request_handler.h"
#include "util/check.h"

namespace vpr::matcher {

// Accepted enrolments waiting to be added together, in arrival order.
struct RequestHandler::Batch {
  std::vector<size_t> members;  // indices into the requests
  std::vector<ReferenceInfo> infos;
  std::vector<VladDescriptor> descriptors;
  std::map<std::string, size_t> keys;               // idempotency key -> the member enrolling it
  std::vector<std::pair<size_t, size_t>> repeats;   // (request, the earlier request of its key)

  void clear() { *this = Batch(); }
};

std::vector<vpr_msgs::msg::Answer> RequestHandler::HandleEnrolments(std::vector<ReceivedDescriptor>& requests) {
  std::vector<vpr_msgs::msg::Answer> answers(requests.size());
  Batch batch;
  for (size_t i = 0; i < requests.size(); ++i) {
    vpr_msgs::msg::Descriptor& r = requests[i].request;
    const RequestStatus status = ValidateDescriptor(r, vocabulary_);
    if (!status.ok()) {
      answers[i] = RefuseDescriptor(r, status.reason, status.kind);
    } else if (!Enrols(r)) {
      answers[i] = RefuseDescriptor(r, "a query on the enrolments topic (send it on the queries topic)", "topic");
    } else if (r.kind() == vpr_msgs::msg::KIND_MAP) {
      Apply(batch, requests, answers);  // its search sees every enrolment before it
      answers[i] = Map(r);
    } else {
      const std::string key = EffectiveKeyOf(r);
      if (!r.allow_duplicate()) {
        const auto earlier = batch.keys.find(key);
        if (earlier != batch.keys.end()) {
          batch.repeats.emplace_back(i, earlier->second);
          continue;
        }
        if (const ReferenceId existing = writer_.database().FindKey(key)) {
          answers[i] = Begin(r);
          SetEnrolled(answers[i], options_.shard.GlobalId(existing), true);
          ++duplicates_;
          continue;
        }
        batch.keys[key] = i;
      }
      batch.infos.push_back(ReferenceInfoOf(r));
      batch.descriptors.push_back(TakeDescriptor(r));
      batch.members.push_back(i);
    }
  }
  Apply(batch, requests, answers);
  for (size_t i = 0; i < requests.size(); ++i) answers[i].match_ms(MillisecondsSince(requests[i].received));
  return answers;
}

void RequestHandler::Apply(Batch& batch, std::vector<ReceivedDescriptor>& requests,
                           std::vector<vpr_msgs::msg::Answer>& answers) {
  if (!batch.members.empty()) {
    std::vector<ReferenceId> ids;
    std::string failure;
    try {
      ids = writer_.AddAll(batch.infos, batch.descriptors);
    } catch (const Error& e) {
      failure = std::string("database refused it: ") + e.what();
    }
    const uint64_t size = database_.size();
    for (size_t j = 0; j < batch.members.size(); ++j) {
      const size_t i = batch.members[j];
      if (!failure.empty()) {
        answers[i] = RefuseDescriptor(requests[i].request, failure, "database");
        continue;
      }
      answers[i] = Begin(requests[i].request);
      SetEnrolled(answers[i], options_.shard.GlobalId(ids[j]), false);
      answers[i].database_size(size);
      ++enrolments_;
    }
  }
  // A repeat of a key enrolled earlier in the batch gets that enrolment's outcome.
  for (const auto& [i, earlier] : batch.repeats) {
    if (answers[earlier].kind() != vpr_msgs::msg::ANSWER_ENROLLED) {
      answers[i] = RefuseDescriptor(requests[i].request, answers[earlier].error(), "database");
      continue;
    }
    answers[i] = Begin(requests[i].request);
    SetEnrolled(answers[i], answers[earlier].reference_id(), true);
    ++duplicates_;
  }
  batch.clear();
}

vpr_msgs::msg::Answer RequestHandler::Map(vpr_msgs::msg::Descriptor& request) {
  vpr_msgs::msg::Answer answer = Begin(request);
  try {
    SearchParams params = ParamsOf(request);
    const int k = params.k;
    const bool owner = options_.shard.Owns(request.source(), request.frame());
    // Looked up in the store the enrolment goes to (DatabaseWriter's ReferenceStore).
    const ReferenceId existing =
        owner && !request.allow_duplicate() ? writer_.database().FindKey(EffectiveKeyOf(request)) : 0;
    ReferenceInfo info = ReferenceInfoOf(request);
    DeciderQuery query = DeciderQueryOf(request, std::move(params));
    // A retry must not find the reference its first try enrolled: it is left out of the decision.
    if (existing) query.exclude_ids.push_back(existing);
    VladDescriptor descriptor = query.descriptor;  // kept for the enrolment
    const DeciderAnswer decision = decider_->Decide(std::move(query));
    SetDecision(answer, decision, options_.shard, k);
    NoteWithoutSignature(decision, request);
    ++queries_;
    if (!owner) {
      SetMapped(answer, false, 0, false);  // the owner shard enrols it
    } else if (existing) {
      SetMapped(answer, false, options_.shard.GlobalId(existing), true);
      ++duplicates_;
    } else if (request.enrol_new_only() && answer.known_place()) {
      SetMapped(answer, false, 0, false);
    } else {
      Mutation m;
      m.kind = Mutation::Kind::kAdd;
      m.info = std::move(info);
      m.descriptor = std::move(descriptor);
      const ReferenceId id = writer_.Apply(std::move(m)).id;
      ++enrolments_;
      SetMapped(answer, true, options_.shard.GlobalId(id), false);
    }
    answer.database_size(database_.size());
  } catch (const Error& e) {
    answer = RefuseDescriptor(request, std::string("database refused it: ") + e.what(), "database");
  }
  return answer;
}

}  // namespace vpr::matcher
