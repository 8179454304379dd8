# vpr-matcher's reply to one request (on /vpr/answers, shared by every client: keep those with your
# client_id). Same layout as idl/vpr_msgs/msg/Answer.idl.
uint8 ANSWER_ENROLLED=0
uint8 ANSWER_MATCHES=1
uint8 ANSWER_ERROR=2
uint8 ANSWER_DONE=3
uint8 ANSWER_MAPPED=4

uint32 wire_version               # this layout: 1
string<=128 client_id
uint64 sequence_number
uint8 kind                        # ANSWER_*
string<=1024 error                # why, for ANSWER_ERROR
# The request's identity: what a SLAM back end ties the answer to
string<=256 source
int64 frame
std_msgs/Header header            # the request image's stamp and frame_id, as sent
# Enrolment (ENROLLED, MAPPED)
uint64 reference_id
bool duplicate                    # the idempotency key was already stored: reference_id is the existing one
bool enrolled                     # MAPPED: whether the frame was also enrolled
# Query (MATCHES, MAPPED)
Match[<=1000] matches             # best first
uint32 top_k
bool known_place                  # decision_value >= threshold
string<=16 decided_on             # "cosine" | "reranked" | "margin" | "sequence"
float32 decision_value
float32 threshold
float32 margin
bool reranked
# Sequence matching (per query source)
bool sequence_valid
uint64 sequence_reference_id
string<=256 sequence_reference_source
int64 sequence_reference_frame
float32 sequence_score
float32 sequence_margin
uint32 sequence_length
# Bookkeeping
float32 match_ms
string<=128 matcher_id
uint64 database_size
uint32 shard_index
uint32 shard_count
uint64 removed
