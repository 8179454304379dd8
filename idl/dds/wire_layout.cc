#include "dds/wire_layout.h"

#include "dds/wire_bounds.h"

namespace vpr::dds {

namespace {

WireField Scalar(const char* name, WireKind kind) { return {name, {kind, 0, nullptr}, false, 0}; }
WireField String(const char* name, uint32_t bound) { return {name, {WireKind::kString, bound, nullptr}, false, 0}; }
WireField Struct(const char* name, const WireStruct& s) { return {name, {WireKind::kStruct, 0, &s}, false, 0}; }
WireField Sequence(const char* name, WireType element, uint32_t bound) { return {name, element, true, bound}; }

constexpr WireType kU8{WireKind::kUint8, 0, nullptr};
constexpr WireType kI32{WireKind::kInt32, 0, nullptr};
constexpr WireType kF32{WireKind::kFloat32, 0, nullptr};
WireType StringOf(uint32_t bound) { return {WireKind::kString, bound, nullptr}; }
WireType StructOf(const WireStruct& s) { return {WireKind::kStruct, 0, &s}; }

using K = WireKind;

const char* ScalarName(WireKind kind) {
  switch (kind) {
    case K::kBool: return "boolean";
    case K::kUint8: return "uint8";
    case K::kUint16: return "uint16";
    case K::kUint32: return "uint32";
    case K::kInt32: return "int32";
    case K::kUint64: return "uint64";
    case K::kInt64: return "int64";
    case K::kFloat32: return "float";
    case K::kString: return "string";
    case K::kStruct: return "struct";
  }
  return "?";
}

std::string TypeName(const WireType& t) {
  if (t.kind == K::kStruct) return t.nested->name;
  if (t.kind == K::kString) return t.bound ? "string<" + std::to_string(t.bound) + ">" : "string";
  return ScalarName(t.kind);
}

}  // namespace

std::string IdlTypeName(const WireField& f) {
  if (!f.sequence) return TypeName(f.type);
  return "sequence<" + TypeName(f.type) + (f.sequence_bound ? "," + std::to_string(f.sequence_bound) : "") + ">";
}

const WireStruct& TimeLayout() {
  static const WireStruct s{"builtin_interfaces::msg::Time", {Scalar("sec", K::kInt32), Scalar("nanosec", K::kUint32)}};
  return s;
}

const WireStruct& HeaderLayout() {
  static const WireStruct s{"std_msgs::msg::Header",
                            {Struct("stamp", TimeLayout()), String("frame_id", kMaxFrameIdBytes)}};
  return s;
}

const WireStruct& ImageLayout() {
  static const WireStruct s{"sensor_msgs::msg::Image",
                            {Struct("header", HeaderLayout()), Scalar("height", K::kUint32),
                             Scalar("width", K::kUint32), String("encoding", kMaxImageEncodingBytes),
                             Scalar("is_bigendian", K::kUint8), Scalar("step", K::kUint32),
                             Sequence("data", kU8, kMaxImageBytes)}};
  return s;
}

const WireStruct& CompressedImageLayout() {
  static const WireStruct s{"sensor_msgs::msg::CompressedImage",
                            {Struct("header", HeaderLayout()), String("format", kMaxImageFormatBytes),
                             Sequence("data", kU8, kMaxImageBytes)}};
  return s;
}

const WireStruct& RegionSignatureLayout() {
  static const WireStruct s{"vpr_msgs::msg::RegionSignature",
                            {Scalar("count", K::kUint16), Scalar("code_bytes", K::kUint16),
                             Sequence("boxes", kU8, kMaxRegionBoxBytes), Sequence("codes", kU8, kMaxRegionCodesBytes)}};
  return s;
}

const WireStruct& DescriptorLayout() {
  static const WireStruct s{
      "vpr_msgs::msg::Descriptor",
      {Scalar("wire_version", K::kUint32), String("client_id", kMaxClientIdBytes),
       Scalar("sequence_number", K::kUint64), Scalar("kind", K::kUint8), String("source", kMaxSourceBytes),
       Scalar("frame", K::kInt64), Struct("header", HeaderLayout()),
       String("vocabulary_id", kMaxVocabularyIdBytes), Scalar("num_words", K::kUint32), Scalar("dim", K::kUint32),
       Sequence("words", kI32, kMaxWords), Sequence("values", kF32, kMaxValues),
       Struct("regions", RegionSignatureLayout()), String("metadata", kMaxMetadataBytes),
       String("idempotency_key", kMaxIdempotencyKeyBytes), Scalar("allow_duplicate", K::kBool),
       Scalar("enrol_new_only", K::kBool), Scalar("top_k", K::kUint32),
       Sequence("include_sources", StringOf(kMaxSourceBytes), kMaxSourceListEntries),
       Sequence("exclude_sources", StringOf(kMaxSourceBytes), kMaxSourceListEntries),
       Scalar("exclude_recent_frames", K::kInt64), Scalar("exclude_recent_ns", K::kInt64)}};
  return s;
}

const WireStruct& CommandLayout() {
  static const WireStruct s{"vpr_msgs::msg::Command",
                            {Scalar("wire_version", K::kUint32), String("client_id", kMaxClientIdBytes),
                             Scalar("sequence_number", K::kUint64), String("command", kMaxCommandBytes),
                             String("argument", kMaxArgumentBytes)}};
  return s;
}

const WireStruct& MatchLayout() {
  static const WireStruct s{"vpr_msgs::msg::Match",
                            {Scalar("reference_id", K::kUint64), String("source", kMaxSourceBytes),
                             Scalar("frame", K::kInt64), Struct("header", HeaderLayout()),
                             Scalar("score", K::kFloat32), Scalar("cosine", K::kFloat32),
                             Scalar("inliers", K::kUint16), String("metadata", kMaxMetadataBytes)}};
  return s;
}

const WireStruct& AnswerLayout() {
  static const WireStruct s{
      "vpr_msgs::msg::Answer",
      {Scalar("wire_version", K::kUint32), String("client_id", kMaxClientIdBytes),
       Scalar("sequence_number", K::kUint64), Scalar("kind", K::kUint8), String("error", kMaxErrorBytes),
       String("source", kMaxSourceBytes), Scalar("frame", K::kInt64), Struct("header", HeaderLayout()),
       Scalar("reference_id", K::kUint64), Scalar("duplicate", K::kBool), Scalar("enrolled", K::kBool),
       Sequence("matches", StructOf(MatchLayout()), kMaxMatches), Scalar("top_k", K::kUint32),
       Scalar("known_place", K::kBool), String("decided_on", kMaxDecidedOnBytes),
       Scalar("decision_value", K::kFloat32), Scalar("threshold", K::kFloat32), Scalar("margin", K::kFloat32),
       Scalar("reranked", K::kBool), Scalar("sequence_valid", K::kBool),
       Scalar("sequence_reference_id", K::kUint64), String("sequence_reference_source", kMaxSourceBytes),
       Scalar("sequence_reference_frame", K::kInt64), Scalar("sequence_score", K::kFloat32),
       Scalar("sequence_margin", K::kFloat32), Scalar("sequence_length", K::kUint32),
       Scalar("match_ms", K::kFloat32), String("matcher_id", kMaxMatcherIdBytes),
       Scalar("database_size", K::kUint64), Scalar("shard_index", K::kUint32), Scalar("shard_count", K::kUint32),
       Scalar("removed", K::kUint64)}};
  return s;
}

const WireStruct& MatcherStatusLayout() {
  static const WireStruct s{
      "vpr_msgs::msg::MatcherStatus",
      {Scalar("wire_version", K::kUint32), String("matcher_id", kMaxMatcherIdBytes), Scalar("uptime_ms", K::kUint64),
       String("vocabulary_id", kMaxVocabularyIdBytes), Scalar("num_words", K::kUint32), Scalar("dim", K::kUint32),
       Scalar("database_size", K::kUint64), Scalar("queries", K::kUint64), Scalar("enrolments", K::kUint64),
       Scalar("rejected", K::kUint64), Scalar("latency_p50_ms", K::kFloat32), Scalar("latency_p90_ms", K::kFloat32),
       Scalar("latency_p99_ms", K::kFloat32), Scalar("shard_index", K::kUint32), Scalar("shard_count", K::kUint32),
       Scalar("not_mine", K::kUint64), String("participant", kMaxParticipantBytes),
       Scalar("refused_participants", K::kUint64), Scalar("refused_samples", K::kUint64),
       Scalar("duplicates", K::kUint64), Scalar("journal_bytes", K::kUint64)}};
  return s;
}

const WireStruct& InputStatusLayout() {
  static const WireStruct s{
      "vpr_msgs::msg::InputStatus",
      {String("source", kMaxSourceBytes), String("role", kMaxRoleBytes), Scalar("received", K::kUint64),
       Scalar("encoded", K::kUint64), Scalar("published", K::kUint64), Scalar("confirmed", K::kUint64),
       Scalar("dropped", K::kUint64), Scalar("lost", K::kUint64), Scalar("failed", K::kUint64),
       Scalar("rejected", K::kUint64), Scalar("rate_hz", K::kFloat32), String("last_error", kMaxLastErrorBytes)}};
  return s;
}

const WireStruct& ExtractorStatusLayout() {
  static const WireStruct s{"vpr_msgs::msg::ExtractorStatus",
                            {Scalar("wire_version", K::kUint32), String("client_id", kMaxClientIdBytes),
                             Scalar("uptime_ms", K::kUint64),
                             Sequence("inputs", StructOf(InputStatusLayout()), kMaxInputs)}};
  return s;
}

std::vector<const WireStruct*> AllLayouts() {
  return {&TimeLayout(),          &HeaderLayout(),        &ImageLayout(),  &CompressedImageLayout(),
          &RegionSignatureLayout(), &DescriptorLayout(),  &CommandLayout(), &MatchLayout(),
          &AnswerLayout(),        &MatcherStatusLayout(), &InputStatusLayout(), &ExtractorStatusLayout()};
}

}  // namespace vpr::dds
