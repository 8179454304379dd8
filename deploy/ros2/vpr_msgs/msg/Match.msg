# One reference in a query's answer. Same layout as idl/vpr_msgs/msg/Match.idl.
uint64 reference_id
string<=256 source
int64 frame
std_msgs/Header header            # the reference image's stamp and frame_id, as enrolled
float32 score                     # the final score (the order of the matches)
float32 cosine                    # the VLAD dot product
uint16 inliers                    # spatial re-ranking: regions that agree (0 when not re-ranked)
string<=65536 metadata
