# What a reference keeps of its regions for spatial re-ranking: region i's box is
# boxes[4i .. 4i+3] = r0, r1, c0, c1 in feature-map cells, its code codes[i*code_bytes ..].
# count 0 = none. Same layout as idl/vpr_msgs/msg/RegionSignature.idl.
uint16 count
uint16 code_bytes
uint8[<=4096] boxes
uint8[<=262144] codes
