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

// ANSWER_MATCHES: matches best first (searched with `k`), each with its reference's source, frame,
// header (stamp, frame_id) and metadata looked up in `database` by the local id (a reference removed
// since the search is left out) and sent with its global id; cosine = score, inliers 0 (no
// re-ranking yet). The decision: known_place = best score >= threshold, decided on "cosine".
void SetMatches(vpr_msgs::msg::Answer& answer, const std::vector<Match>& matches, const ReferenceDatabase& database,
                const ShardIdentity& shard, int k);

// ANSWER_MAPPED after SetMatches: whether the frame was enrolled and as which reference (0: not).
void SetMapped(vpr_msgs::msg::Answer& answer, bool enrolled, ReferenceId reference_id, bool duplicate);

// ANSWER_ERROR; a reason longer than the wire's bound is cut (with "...").
void SetError(vpr_msgs::msg::Answer& answer, const std::string& reason);
void SetDone(vpr_msgs::msg::Answer& answer);
// ANSWER_DONE of a removal command.
void SetRemoved(vpr_msgs::msg::Answer& answer, uint64_t removed);

}  // namespace vpr::matcher
