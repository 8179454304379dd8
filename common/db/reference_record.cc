#include "db/reference_record.h"

#include "util/check.h"

namespace vpr {

void WriteReferenceRecord(ByteWriter& w, const ReferenceInfo& info, const VladDescriptor& d) {
  w.U64(info.id);
  w.String(info.source);
  w.U64(static_cast<uint64_t>(info.frame));
  w.U64(static_cast<uint64_t>(info.stamp_ns));
  w.String(info.metadata);
  w.U32(static_cast<uint32_t>(d.words.size()));
  for (WordId u : d.words) w.I32(u);
  w.Floats(d.values.data(), d.values.size());
}

void ReadReferenceRecord(ByteReader& r, int V, int K, const std::string& context, ReferenceInfo* info,
                         VladDescriptor* d) {
  info->id = r.U64();
  info->source = r.String(kMaxSourceLength);
  info->frame = static_cast<int64_t>(r.U64());
  info->stamp_ns = static_cast<int64_t>(r.U64());
  info->metadata = r.String(kMaxMetadataLength);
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

}  // namespace vpr
