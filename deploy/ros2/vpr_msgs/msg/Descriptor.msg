# A Region-VLAD descriptor sent to vpr-matcher: an enrolment (KIND_ENROL, on /vpr/enrolments), a
# query (KIND_QUERY, on /vpr/queries), both at once (KIND_MAP, on /vpr/enrolments), or a handshake
# ping (KIND_PING). Same layout as idl/vpr_msgs/msg/Descriptor.idl; fields are only ever appended.
uint8 KIND_ENROL=0
uint8 KIND_QUERY=1
uint8 KIND_MAP=2
uint8 KIND_PING=3

uint32 wire_version               # this layout: 1
string<=128 client_id             # unique per sending process (its answers carry it back)
uint64 sequence_number            # per client, from 1 (0 = handshake ping)
uint8 kind                        # KIND_*
string<=256 source                # robot / camera id
int64 frame                       # frame number within the source
std_msgs/Header header            # the image's capture stamp and frame_id
string<=16 vocabulary_id          # the vocabulary's id, 8 hex digits
uint32 num_words                  # V
uint32 dim                        # K
int32[<=4096] words               # sorted ids of the non-empty words
float32[<=1048576] values         # words x dim floats, word-major
RegionSignature regions           # for spatial re-ranking; count 0 = none
string<=65536 metadata            # free form, carried through
# Enrolment (ENROL, MAP)
string<=256 idempotency_key       # empty = source + frame; a repeat is answered with the existing id
bool allow_duplicate              # true: enrol even when the key is already stored
bool enrol_new_only               # MAP: enrol only when the place is not known
# Query (QUERY, MAP)
uint32 top_k                      # 0 = the matcher's default
string<=256[<=64] include_sources # empty = all sources
string<=256[<=64] exclude_sources
int64 exclude_recent_frames       # loop closure: leave out this source's last M frames (0 = off)
int64 exclude_recent_ns           # and its references younger than this (0 = off)
