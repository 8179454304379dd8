#include "db/reference_record.h"

#include "util/check.h"

namespace vpr {

void WriteReferenceRecord(ByteWriter& w, const ReferenceInfo& info, const VladDescriptor& d) {
  w.U64(info.id);
  w.String(info.source);
  w.U64(static_cast<uint64_t>(info.frame));
  w.U64(static_cast<uint64_t>(info.stamp_ns));
  w.String(info.frame_id);
  w.String(info.key);
  w.String(info.metadata);
  const RegionSignature& regions = info.regions;
  w.U32(static_cast<uint32_t>(regions.count));
  w.U32(static_cast<uint32_t>(regions.code_bytes));
  w.Bytes(regions.boxes.data(), regions.boxes.size());
  w.Bytes(regions.codes.data(), regions.codes.size());
  w.U32(static_cast<uint32_t>(d.words.size()));
  for (WordId u : d.words) w.I32(u);
  w.Floats(d.values.data(), d.values.size());
}

namespace {

void ReadRegions(ByteReader& r, const std::string& context, ReferenceId id, RegionSignature* regions) {
  const uint32_t count = r.U32();
  const uint32_t code_bytes = r.U32();
  VPR_CHECK(count <= static_cast<uint32_t>(kMaxSignatureRegions) &&
                code_bytes <= static_cast<uint32_t>(kMaxRegionCodeBytes),
            context, "reference ", id, " claims ", count, " regions of ", code_bytes, " code bytes (at most ",
            kMaxSignatureRegions, " of ", kMaxRegionCodeBytes, ")");
  const uint64_t need = uint64_t{count} * (4 + uint64_t{code_bytes});
  VPR_CHECK(need <= r.remaining(), context, "truncated in reference ", id, " (", count, " regions need ", need,
            " bytes, ", r.remaining(), " left)");
  regions->count = static_cast<int>(count);
  regions->code_bytes = static_cast<int>(code_bytes);
  regions->boxes.resize(size_t{count} * 4);
  regions->codes.resize(size_t{count} * code_bytes);
  r.Bytes(regions->boxes.data(), regions->boxes.size());
  r.Bytes(regions->codes.data(), regions->codes.size());
}

}  // namespace

void ReadReferenceRecord(ByteReader& r, uint32_t layout, int V, int K, const std::string& context,
                         ReferenceInfo* info, VladDescriptor* d) {
  VPR_CHECK(layout == 1 || layout == 2, context, "unknown reference record layout ", layout);
  info->id = r.U64();
  info->source = r.String(kMaxSourceLength);
  info->frame = static_cast<int64_t>(r.U64());
  info->stamp_ns = static_cast<int64_t>(r.U64());
  if (layout >= 2) {
    info->frame_id = r.String(kMaxFrameIdLength);
    info->key = r.String(kMaxKeyLength);
  } else {
    info->frame_id.clear();
    info->key = DefaultReferenceKey(info->source, info->frame);
  }
  info->metadata = r.String(kMaxMetadataLength);
  if (layout >= 2) {
    ReadRegions(r, context, info->id, &info->regions);
  } else {
    info->regions = RegionSignature{};
  }
  d->V = V;
  d->K = K;
  const uint32_t n_words = r.U32();
  VPR_CHECK(n_words <= static_cast<uint32_t>(V), context, "reference ", info->id, " claims ", n_words,
            " words of V=", V);
  const uint64_t need = static_cast<uint64_t>(n_words) * (4 + 4 * static_cast<uint64_t>(K));
  VPR_CHECK(need <= r.remaining(), context, "truncated in reference ", info->id, " (", n_words, " words of K=", K,
            " need ", need, " bytes, ", r.remaining(), " left)");
  d->words.resize(n_words);
  for (WordId& u : d->words) u = r.I32();
  d->values.resize(static_cast<size_t>(n_words) * K);
  r.Floats(d->values.data(), d->values.size());
}

uint64_t MaxReferenceRecordBytes(int V, int K) {
  const uint64_t v = static_cast<uint64_t>(V), k = static_cast<uint64_t>(K);
  const uint64_t strings = (4 + kMaxSourceLength) + (4 + kMaxFrameIdLength) + (4 + kMaxKeyLength) +
                           (4 + kMaxMetadataLength);
  const uint64_t regions = 4 + 4 + uint64_t{kMaxSignatureRegions} * (4 + uint64_t{kMaxRegionCodeBytes});
  return 8 + 8 + 8 + strings + regions + 4 + 4 * v + 4 * v * k;
}

}  // namespace vpr
