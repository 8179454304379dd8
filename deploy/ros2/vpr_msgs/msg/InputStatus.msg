# One input of a vpr-extractor. Same layout as idl/vpr_msgs/msg/InputStatus.idl.
string<=256 source
string<=16 role                   # "reference" | "query" | "map"
uint64 received
uint64 encoded
uint64 published
uint64 confirmed
uint64 dropped
uint64 lost
uint64 failed
uint64 rejected
float32 rate_hz
string<=1024 last_error
