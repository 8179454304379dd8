// Library results -> the wire's vpr::msg::Answer (the matcher's only outgoing direction besides its
// status). Every answer echoes the request's (client_id, sequence_number), which is how a client
// pairs it with what it sent (ROS 2 services do the same with their request id).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "Answer.h"
#include "db/reference_database.h"
#include "shard_identity.h"

namespace vpr::matcher {

// The fields every answer of this matcher carries: correlation, matcher id, database size, the
// new-place threshold in force and the shard that answers.
vpr::msg::Answer AnswerTo(const std::string& client_id, uint64_t sequence_number, const std::string& matcher_id,
                          uint64_t database_size, float new_place_threshold, const ShardIdentity& shard);

// `reference_id`: the global id (ShardIdentity::GlobalId of the database's own).
void SetEnrolled(vpr::msg::Answer& answer, ReferenceId reference_id);

// Matches best first (searched with `k`), each with its reference's source, frame and metadata looked
// up in `database` by the local id (a reference removed since the search is left out) and sent with its
// global id. known_place: best score >= the threshold.
void SetMatches(vpr::msg::Answer& answer, const std::vector<Match>& matches, const ReferenceDatabase& database,
                const ShardIdentity& shard, int k);

void SetError(vpr::msg::Answer& answer, const std::string& reason);
void SetDone(vpr::msg::Answer& answer);
// ANSWER_DONE of a removal command.
void SetRemoved(vpr::msg::Answer& answer, uint64_t removed);

}  // namespace vpr::matcher
