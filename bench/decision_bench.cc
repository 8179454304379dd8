// vpr_bench_decision: the cost of the decision layer (issue 12), single-threaded, beside the
// pipeline's own (vpr_bench_pipeline):
//   - the region signature of one image (RegionCoder::Encode: Hellinger, projection, signs), the
//     encoding cost re-ranking adds to every reference and query;
//   - one spatial verification (mutual nearest neighbours + consensus) of two real signatures;
//   - the single-image decision of one query: K candidates re-ranked, ordered, margin (target: K=10
//     at N=400 adds <= 3 ms per query);
//   - one SequenceMatcher::Push at R references (target: <= 1 ms at R = 10k, L = 10).
// Signatures come from Gardens Point (queries day_left, references night_right, frame i against the
// K references around frame i, so the match counts are those of real candidate lists); no vocabulary
// is needed. Skips without the shared data.
#include <cmath>
#include <cstdio>
#include <random>

#include "bench_setup.h"
#include "bench_stats.h"
#include "cnn/feature_network.h"
#include "decision/sequence_matcher.h"
#include "decision/single_image.h"
#include "io/image_folder.h"
#include "regions/region_detector.h"
#include "rerank/region_code.h"
#include "rerank/spatial_match.h"
#include "util/check.h"
#include "util/flags.h"

namespace vpr::bench {
namespace {

const char* kHelp =
    "usage: vpr_bench_decision [flags]\n"
    "  Per-call timings (median, p90, mean, min) of the decision layer, single-threaded.\n"
    "  --frames N          Gardens Point frames per traverse for the signatures (default 60)\n"
    "  --regions N         regions per image (default 400, the shipped N)\n"
    "  --candidates K      candidates re-ranked per query (default 10)\n"
    "  --references R      references of the sequence rows (default 10000)\n"
    "  --sources S         reference sources they are spread over (default 10)\n"
    "  --length L          sequence length (default 10)\n"
    "  --clock wall|cpu    clock of the timings (default cpu: this thread's CPU time)\n";

struct Signed {
  std::vector<RegionSignature> signatures;
  Stats encode;  // ms per image, RegionCoder::Encode only
};

// The network's regions and features for each image, then the timed signature.
Signed Signatures(FeatureNetwork& net, const std::vector<std::string>& images, const RegionOptions& regions,
                  ClockKind clock) {
  Signed out;
  std::vector<double> ms;
  std::unique_ptr<RegionCoder> coder;
  for (const std::string& path : images) {
    const FeatureMaps maps = net.Compute(ReadImage(path));
    if (!coder) coder = std::make_unique<RegionCoder>(maps.K);
    const std::vector<Region> r = DetectRegions(maps, regions);
    const std::vector<float> f = RegionalFeatures(maps, r);
    const Stopwatch watch(clock);
    out.signatures.push_back(coder->Encode(f.data(), r));
    ms.push_back(watch.ElapsedMs());
  }
  out.encode = Summarize(ms);
  return out;
}

int Run(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("%s", kHelp);
    return 0;
  }
  flags.AllowOnly({"help", "frames", "regions", "candidates", "references", "sources", "length", "clock"});
  const int frames = flags.Int("frames", 60), k = flags.Int("candidates", 10);
  const int references = flags.Int("references", 10000), sources = flags.Int("sources", 10);
  const int length = flags.Int("length", 10);
  const ClockKind clock = ParseClockKind(flags.String("clock", "cpu"));
  VPR_CHECK(frames >= 2 && k >= 1 && references >= sources && sources >= 1 && length >= 1,
            "need --frames >= 2, --candidates >= 1, --references >= --sources >= 1, --length >= 1");
  RegionOptions regions;
  regions.top_n = flags.Int("regions", regions.top_n);
  regions.Check();
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  const std::string missing = MissingSharedData(spec, {GardensPointDir("day_left"), GardensPointDir("night_right")});
  if (!missing.empty()) {
    std::printf("vpr_bench_decision: skipped: %s (shared data absent; set VPR_SHARED_DIR, now '%s')\n",
                missing.c_str(), SharedDir().c_str());
    return 0;
  }
  std::vector<std::string> q = ListImages(GardensPointDir("day_left")), r = ListImages(GardensPointDir("night_right"));
  q.resize(std::min<size_t>(q.size(), frames));
  r.resize(std::min<size_t>(r.size(), frames));
  FeatureNetwork net(spec, spec.default_blob);
  const Signed qs = Signatures(net, q, regions, clock), rs = Signatures(net, r, regions, clock);
  double regions_q = 0, bytes_r = 0;
  for (const auto& s : qs.signatures) regions_q += s.count;
  for (const auto& s : rs.signatures) bytes_r += static_cast<double>(s.bytes());
  std::printf("vpr_bench_decision: %s %s, N=%d, %d frames each of day_left (queries) and night_right; code %s\n",
              spec.name.c_str(), spec.default_blob.c_str(), regions.top_n, frames, kRegionCodeName);
  std::printf("signatures: %.1f distinct regions per query, %.0f bytes per reference; clock %s, single thread\n\n",
              regions_q / static_cast<double>(qs.signatures.size()), bytes_r / static_cast<double>(rs.signatures.size()),
              ToString(clock));

  // Candidate lists: query i against the K references nearest frame i (the true place among them).
  SingleImageOptions options;
  options.candidates = k;
  std::vector<double> verify, decide, matches;
  const int nq = static_cast<int>(qs.signatures.size()), nr = static_cast<int>(rs.signatures.size());
  for (int i = 0; i < nq; ++i) {
    std::vector<Candidate> candidates;
    for (int c = 0; c < k; ++c) {
      const int j = std::min(nr - 1, std::max(0, i - k / 2) + c);
      candidates.push_back({static_cast<uint64_t>(c), "night_right", j, 0.3f - 0.01f * c, 0.f, -1});
      const Stopwatch watch(clock);
      const SpatialMatch m = VerifySpatially(qs.signatures[i], rs.signatures[j], options.tolerance);
      verify.push_back(watch.ElapsedMs());
      matches.push_back(m.matches);
    }
    const auto of = [&](const Candidate& c) { return &rs.signatures[c.frame]; };
    const Stopwatch watch(clock);
    const SingleImageDecision d = DecideSingleImage(qs.signatures[i], candidates, of, options);
    decide.push_back(watch.ElapsedMs());
    VPR_CHECK(d.candidates.size() == static_cast<size_t>(k), "bench: decision list of ", d.candidates.size());
  }

  // Sequence: R references over S sources, random scores (the cost does not depend on them), a
  // stream of queries pushed one by one; the first L - 1 pushes fill the history and are not timed.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-0.1f, 0.4f);
  SequenceOptions sequence;
  sequence.length = length;
  SequenceMatcher matcher(sequence);
  std::vector<double> push;
  const int per_source = references / sources;
  for (int t = 0; t < length - 1 + 200; ++t) {
    std::vector<SourceScores> scores(sources);
    for (int s = 0; s < sources; ++s) {
      scores[s].source = "robot" + std::to_string(s);
      scores[s].scores.resize(per_source);
      for (float& x : scores[s].scores) x = uniform(rng);
    }
    const Stopwatch watch(clock);
    const SequenceResult res = matcher.Push(t, 0, std::move(scores));
    if (t >= length - 1) push.push_back(watch.ElapsedMs());
    VPR_CHECK(res.valid, "bench: no sequence result");
  }

  PrintStatsHeader("ms");
  PrintStatsRow("region signature of one image (RegionCoder::Encode)", qs.encode, 1.0, 3,
                "on top of regions + features + VLAD");
  PrintStatsRow("spatial verification of one pair", Summarize(verify), 1.0, 4,
                std::to_string(static_cast<int>(Summarize(matches).mean)) + " mutual matches on average");
  PrintStatsRow("single-image decision, K=" + std::to_string(k) + " re-ranked + margin", Summarize(decide), 1.0, 3,
                "target <= 3 ms at K=10, N=400");
  PrintStatsRow("sequence push, R=" + std::to_string(per_source * sources) + " in " + std::to_string(sources) +
                    " sources, L=" + std::to_string(length) + ", " + std::to_string(sequence.Speeds().size()) +
                    " speeds",
                Summarize(push), 1.0, 3, "target <= 1 ms at R=10k");
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  try {
    return vpr::bench::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr_bench_decision: %s\n", e.what());
    return 1;
  }
}
