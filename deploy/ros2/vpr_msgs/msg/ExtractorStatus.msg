# Published by each vpr-extractor on /vpr/extractor_status (transient local). Same layout as
# idl/vpr_msgs/msg/ExtractorStatus.idl.
uint32 wire_version               # this layout: 1
string<=128 client_id
uint64 uptime_ms
InputStatus[<=64] inputs
