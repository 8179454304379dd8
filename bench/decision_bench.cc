// vpr_bench_decision: the cost of the decision layer (issue 12), single-threaded, beside the
// pipeline's own (vpr_bench_pipeline):
//   - the region signature of one image (RegionCoder::Encode: Hellinger, projection, signs), the
//     encoding cost re-ranking adds to every reference and query;
//   - one spatial verification (mutual nearest neighbours + consensus) of two real signatures;
//   - the single-image decision of one query: K candidates re-ranked, ordered, margin (target: K=10
//     at N=400 adds <= 3 ms per query);
//   - what sequence matching adds to a query at R references (target: <= 1 ms at R = 10k, L = 10):
//     the score-all pass, the push, and QueryDecider::Decide with and without sequences.
// Signatures come from Gardens Point (queries day_left, references night_right, frame i against the
// K references around frame i, so the match counts are those of real candidate lists); no vocabulary
// is needed. Skips without the shared data.
#include <cmath>
#include <cstdio>
#include <random>

#include "bench_setup.h"
#include "bench_stats.h"
#include "cnn/feature_network.h"
#include "db/reference_database.h"
#include "decision/query_decider.h"
#include "decision/sequence_matcher.h"
#include "decision/single_image.h"
#include "io/image_folder.h"
#include "regions/region_detector.h"
#include "rerank/region_code.h"
#include "rerank/spatial_match.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::bench {
namespace {

// What the benchmark is told.
struct DecisionBenchSettings {
  int frames = 60;                      // --frames N: Gardens Point frames per traverse for the signatures
  int regions = RegionOptions{}.top_n;  // --regions N: regions per image (the shipped N)
  int candidates = 10;                  // --candidates K: candidates re-ranked per query
  int references = 10000;               // --references R: references of the sequence rows
  int sources = 10;                     // --sources S: reference sources they are spread over
  int length = 10;                      // --length L: sequence length
  std::string clock = "cpu";            // --clock wall|cpu
};

void Bind(CLI::App& app, DecisionBenchSettings* s) {
  app.add_option("--frames", s->frames, "Gardens Point frames per traverse for the signatures")
      ->type_name("N")
      ->check(InRange(2, 1000000));
  app.add_option("--regions", s->regions, "regions per image (the shipped N)")->type_name("N");
  app.add_option("--candidates", s->candidates, "candidates re-ranked per query")
      ->type_name("K")
      ->check(InRange(1, 100000));
  app.add_option("--references", s->references, "references of the sequence rows (>= --sources)")
      ->type_name("R")
      ->check(InRange(1, 100000000));
  app.add_option("--sources", s->sources, "reference sources they are spread over")
      ->type_name("S")
      ->check(InRange(1, 100000));
  app.add_option("--length", s->length, "sequence length")->type_name("L")->check(InRange(1, 100000));
  app.add_option("--clock", s->clock, "clock of the timings: wall, or cpu (this thread's CPU time)")
      ->type_name("wall|cpu")
      ->check(OneOf({"wall", "cpu"}));
  app.final_callback([s] {
    VPR_CHECK(s->references >= s->sources, "--references (", s->references, ") must be >= --sources (", s->sources,
              ")");
  });
}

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

// What sequence matching adds to a query at R references in S sources (frames 0.. of each): the
// score-all rows (SearchAndScoreAll against Search), the push, and the whole difference of
// QueryDecider::Decide with and without sequence matching, measured in pairs on the same query. The
// references and queries hold one word (the same) of K=16 random values, so every score is a
// distinct random number (the push's branches see real data) while the VLAD dot products cost
// little: the timings are those of the passes over all R references. The dot products of a real
// search are the same with or without sequences.
struct SequenceCost {
  int references = 0;
  int speeds = 0;
  Stats search, search_all, rows, push, decide_off, decide_on, added;
};

SequenceCost MeasureSequence(int references, int sources, int length, ClockKind clock) {
  constexpr int kV = 256, kK = 16;
  DatabaseOptions options;
  options.vocabulary_id = "bench";
  options.V = kV;
  options.K = kK;
  options.threads = 1;
  const std::unique_ptr<ReferenceDatabase> db = CreateDatabase(options);
  std::mt19937 rng(5);
  std::normal_distribution<float> normal;
  auto one_word = [&] {
    VladDescriptor d;
    d.V = kV;
    d.K = kK;
    d.words = {0};
    d.values.resize(kK);
    for (float& v : d.values) v = normal(rng) * 0.25f;
    return d;
  };
  const int per_source = references / sources;
  for (int s = 0; s < sources; ++s) {
    for (int f = 0; f < per_source; ++f) {
      ReferenceInfo info;
      info.source = "robot" + std::to_string(s);
      info.frame = f;
      db->Add(info, one_word());
    }
  }
  SequenceCost cost;
  cost.references = per_source * sources;
  SequenceOptions sequence;
  sequence.length = length;
  cost.speeds = static_cast<int>(sequence.Speeds().size());
  DeciderOptions off;
  DeciderOptions on = off;
  on.sequence = true;
  on.sequence_options = sequence;
  QueryDecider decide_off(*db, off), decide_on(*db, on);
  SequenceMatcher matcher(sequence);
  std::vector<double> search, search_all, rows, push, decide_without, decide_with, added;
  SearchParams params;
  params.k = 10;
  for (int t = 0; t < length - 1 + 200; ++t) {
    DeciderQuery query;
    query.descriptor = one_word();
    query.source = "query robot";
    query.frame = t;
    query.params = params;
    Stopwatch watch(clock);
    db->Search(query.descriptor, params);
    const double s1 = watch.ElapsedMs();
    ScoresBySource all;
    watch.Restart();
    db->SearchAndScoreAll(query.descriptor, params, &all);
    const double s2 = watch.ElapsedMs();
    watch.Restart();
    const SequenceResult r = matcher.Push(t, 0, std::move(all.rows));
    const double p = watch.ElapsedMs();
    VPR_CHECK(r.valid, "bench: no sequence result");
    watch.Restart();
    decide_off.Decide(query);
    const double d1 = watch.ElapsedMs();
    watch.Restart();
    const DeciderAnswer a = decide_on.Decide(query);
    const double d2 = watch.ElapsedMs();
    VPR_CHECK(a.sequence.valid, "bench: no sequence result from the decider");
    if (t < length - 1) continue;  // the history fills: not timed
    search.push_back(s1);
    search_all.push_back(s2);
    rows.push_back(s2 - s1);
    push.push_back(p);
    decide_without.push_back(d1);
    decide_with.push_back(d2);
    added.push_back(d2 - d1);
  }
  cost.search = Summarize(search);
  cost.search_all = Summarize(search_all);
  cost.rows = Summarize(rows);
  cost.push = Summarize(push);
  cost.decide_off = Summarize(decide_without);
  cost.decide_on = Summarize(decide_with);
  cost.added = Summarize(added);
  return cost;
}

int Run(const DecisionBenchSettings& settings) {
  const int frames = settings.frames, k = settings.candidates;
  const int references = settings.references, sources = settings.sources;
  const int length = settings.length;
  const ClockKind clock = ParseClockKind(settings.clock);
  RegionOptions regions;
  regions.top_n = settings.regions;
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

  const SequenceCost sequence = MeasureSequence(references, sources, length, clock);
  PrintStatsHeader("ms");
  PrintStatsRow("region signature of one image (RegionCoder::Encode)", qs.encode, 1.0, 3,
                "on top of regions + features + VLAD");
  PrintStatsRow("spatial verification of one pair", Summarize(verify), 1.0, 4,
                std::to_string(static_cast<int>(Summarize(matches).mean)) + " mutual matches on average");
  PrintStatsRow("single-image decision, K=" + std::to_string(k) + " re-ranked + margin", Summarize(decide), 1.0, 3,
                "target <= 3 ms at K=10, N=400");
  std::printf("\nsequence matching at R=%d references in %d sources (K=16 rows: the dot products cost little)\n",
              sequence.references, sources);
  PrintStatsRow("search, top 10", sequence.search, 1.0, 3, "the pass a query makes anyway");
  PrintStatsRow("search + score every reference", sequence.search_all, 1.0, 3, "SearchAndScoreAll: + per-source rows");
  PrintStatsRow("  the rows alone (paired difference)", sequence.rows, 1.0, 3);
  PrintStatsRow("sequence push, L=" + std::to_string(length) + ", " + std::to_string(sequence.speeds) + " speeds",
                sequence.push, 1.0, 3);
  PrintStatsRow("QueryDecider::Decide, sequence off", sequence.decide_off, 1.0, 3);
  PrintStatsRow("QueryDecider::Decide, sequence on", sequence.decide_on, 1.0, 3);
  PrintStatsRow("added by sequences (paired difference)", sequence.added, 1.0, 3, "target <= 1 ms at R=10k");
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"Per-call timings (median, p90, mean, min) of the decision layer, single-threaded.",
               "vpr_bench_decision"};
  vpr::SetUpCommandLine(app);
  vpr::bench::DecisionBenchSettings settings;
  vpr::bench::Bind(app, &settings);
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Run(settings); });
}
