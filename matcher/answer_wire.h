// Library results -> the wire's vpr_msgs::msg::Answer (the matcher's only outgoing direction besides
// its status). Every answer echoes the request's (client_id, sequence_number), which is how a client
// pairs it with what it sent (ROS 2 services do the same with their request id), and a descriptor's
// answer also its identity (source, frame, header): what a SLAM back end ties the answer to.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "Answer.h"
#include "Descriptor.h"
#include "db/reference_database.h"
#include "decision/query_decider.h"
#include "shard_identity.h"

namespace vpr::matcher {

// The fields every answer of this matcher carries: wire version, correlation, matcher id, database
// size, the threshold in force and the shard that answers.
vpr_msgs::msg::Answer AnswerTo(const std::string& client_id, uint64_t sequence_number, const std::string& matcher_id,
                               uint64_t database_size, float threshold, const ShardIdentity& shard);

// Echoes the request's source, frame and header (stamp and frame_id as sent).
void SetIdentity(vpr_msgs::msg::Answer& answer, const vpr_msgs::msg::Descriptor& request);

// `reference_id`: the global id (ShardIdentity::GlobalId of the database's own); `duplicate`: it is
// the id already stored under the request's idempotency key.
void SetEnrolled(vpr_msgs::msg::Answer& answer, ReferenceId reference_id, bool duplicate);

// ANSWER_MATCHES from the decider (decision/query_decider.h): the matches best first by final score
// (the decision list, then further references by cosine), `k` of them, each with its cosine, final
// score and inliers (0 where re-ranking was unavailable). A shard sends its k too; the client merges
// them by final score (matcher/client/shard_merge.h): equal to one matcher's for cosine scores, not
// always with re-ranking (a reference outside the union's K best by cosine may re-rank in). Then the
// answer's margin, reranked, the decision (decided_on, decision_value, threshold, known_place) and
// the sequence_* fields (the sequence reference's id global).
void SetDecision(vpr_msgs::msg::Answer& answer, const DeciderAnswer& decision, const ShardIdentity& shard, int k);

// ANSWER_MAPPED after SetDecision: whether the frame was enrolled and as which reference (0: not).
void SetMapped(vpr_msgs::msg::Answer& answer, bool enrolled, ReferenceId reference_id, bool duplicate);

// ANSWER_ERROR; a reason longer than the wire's bound is cut (with "...").
void SetError(vpr_msgs::msg::Answer& answer, const std::string& reason);
void SetDone(vpr_msgs::msg::Answer& answer);
// ANSWER_DONE of a removal command.
void SetRemoved(vpr_msgs::msg::Answer& answer, uint64_t removed);

}  // namespace vpr::matcher
