# Run after fastddsgen: cmake -DSRC=DIR -DDST=DIR -DNAME=Name -P std_string_members.cmake
# Copies the four files fastddsgen made for one IDL file from SRC (where it also wrote code for every
# file that IDL includes, which other commands generate: copying only these keeps each file written
# by one command) to DST, changing one thing: fastddsgen 2.3 declares a bounded IDL string<N> as
# eprosima::fastrtps::fixed_string<N>, an inline array of N+1 bytes that is zeroed on construction,
# copied whole (65,537 bytes for each Match's metadata, 66 MB for an Answer of 1000 matches) and
# truncates silently on assignment. Those members become std::string. Everything else stays as
# generated: getMaxCdrSerializedSize keeps the bounds, so the types stay bounded (readers preallocate
# and drop as docs/dds.md "Bounds" says), and dds/cdr_check.h enforces every bound on each sample.
foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
  file(READ "${SRC}/${NAME}${suffix}" text)
  string(REGEX REPLACE "eprosima::fastrtps::fixed_string<[0-9]+>" "std::string" text "${text}")
  file(WRITE "${DST}/${NAME}${suffix}" "${text}")
endforeach()
