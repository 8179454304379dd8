# An administrator command to vpr-matcher (on /vpr/commands): "save", "ping", "remove" (argument: a
# reference id in decimal), "remove_source" (argument: a source). Same layout as
# idl/vpr_msgs/msg/Command.idl.
uint32 wire_version               # this layout: 1
string<=128 client_id
uint64 sequence_number
string<=32 command
string<=256 argument
