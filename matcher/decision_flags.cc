#include "decision_flags.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "util/check.h"
#include "util/flag_checks.h"

namespace vpr::matcher {

namespace {

std::string Trimmed(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

float DefaultThreshold(DecisionVariable variable) {
  switch (variable) {
    case DecisionVariable::kCosine: return 0.1f;
    case DecisionVariable::kReranked: return 0.3494f;
    case DecisionVariable::kMargin: return 0.0852f;
    case DecisionVariable::kSequence: return 0.1640f;
    case DecisionVariable::kSequenceMargin: return 0.0204f;
  }
  return 0.f;
}

void AddDecisionFlags(CLI::App& app, DecisionFlags* f) {
  const std::string group = "Decisions (docs/dds.md, Decisions)";
  app.add_option("--rerank", f->rerank,
                 "decision list: the K best by cosine, re-scored by spatial verification of region signatures "
                 "(0 = off: the margin over the 10 best cosines)")
      ->type_name("K")
      ->group(group);
  app.add_option("--rerank-tolerance", f->rerank_tolerance,
                 "cells an inlier's box displacement may differ from the consensus")
      ->type_name("T")
      ->group(group);
  app.add_option("--rerank-weight", f->rerank_weight, "re-ranked score = cosine + W * inliers / query regions")
      ->type_name("W")
      ->group(group);
  app.add_option("--margin-window", f->margin_window,
                 "margin runner-up: best reference outside +-W frames of the best's source")
      ->type_name("W")
      ->group(group);
  app.add_option("--sequence", f->sequence,
                 "match sequences of each query source's last L queries (0 = off; off and refused on a sharded "
                 "matcher)")
      ->type_name("L")
      ->default_str("10")
      ->group(group);
  app.add_option("--sequence-speeds", f->sequence_speeds, "relative speeds of the sequence lines, MIN:MAX or MIN:MAX:STEP")
      ->type_name("SPEEDS")
      ->default_str("0.8:1.25:0.05")
      ->group(group);
  app.add_option("--sequence-max-gap", f->sequence_max_gap, "a query frame jump above G restarts the source's sequence")
      ->type_name("G")
      ->group(group);
  app.add_option("--decide-on", f->decide_on,
                 "known place when V >= --threshold; V: cosine | reranked | margin | sequence | sequence-margin "
                 "(sharded: reranked, and only cosine|reranked)")
      ->type_name("V")
      ->default_str("margin")
      ->check(OneOf({"cosine", "reranked", "margin", "sequence", "sequence-margin"}))
      ->group(group);
  app.add_option("--threshold", f->threshold,
                 "the decision's threshold; default: V's threshold at precision 0.99 in docs/results.md: margin 0.0852, reranked 0.3494, "
                 "sequence 0.164, sequence-margin 0.0204; cosine 0.1")
      ->type_name("T")
      ->default_str("")
      ->group(group);
}

DeciderOptions DecisionOptionsFrom(const DecisionFlags& f, const ShardIdentity& shard) {
  DeciderOptions o;
  SingleImageOptions& s = o.single;
  const int k = f.rerank;
  VPR_CHECK(k >= 0, "--rerank must be >= 0 (0 = off), got ", k);
  s.rerank = k > 0;
  if (k > 0) s.candidates = k;
  s.tolerance = f.rerank_tolerance;
  s.weight = f.rerank_weight;
  s.margin.window = f.margin_window;
  VPR_CHECK(std::isfinite(s.tolerance) && s.tolerance >= 0.f, "--rerank-tolerance must be >= 0 cells, got ",
            s.tolerance);
  VPR_CHECK(std::isfinite(s.weight) && s.weight >= 0.f, "--rerank-weight must be >= 0, got ", s.weight);
  VPR_CHECK(s.margin.window >= 0, "--margin-window must be >= 0 frames, got ", s.margin.window);

  SequenceOptions& q = o.sequence_options;
  const int length = f.sequence >= 0 ? f.sequence : (shard.sharded() ? 0 : kDefaultSequenceLength);
  VPR_CHECK(f.sequence >= -1, "--sequence must be >= 0 (0 = off), got ", f.sequence);
  VPR_CHECK(length == 0 || !shard.sharded(), "--sequence ", length,
            ": sequence matching needs an unsharded matcher (a source's frames are spread over the shards, so "
            "no shard sees its sequences; docs/dds.md, Sharding)");
  o.sequence = length > 0;
  if (length > 0) q.length = length;
  if (!f.sequence_speeds.empty()) {
    try {
      ParseSpeedRange(f.sequence_speeds, &q);
    } catch (const Error& e) {
      Fail("--sequence-speeds: ", e.what());
    }
  }
  q.max_frame_gap = f.sequence_max_gap;
  VPR_CHECK(q.max_frame_gap >= 1, "--sequence-max-gap must be >= 1 frames, got ", q.max_frame_gap);
  q.margin_window = s.margin.window;

  // A shard's margin is over its own list only; the client's merge (matcher/client/shard_merge.h)
  // keeps the best final score, not the margin of the merged list, so shards decide on that.
  if (shard.sharded()) o.decide_on = DecisionVariable::kReranked;
  if (!f.decide_on.empty()) {
    try {
      o.decide_on = ParseDecisionVariable(f.decide_on);
    } catch (const Error& e) {
      Fail("--decide-on: ", e.what());
    }
  }
  VPR_CHECK(!IsSequenceVariable(o.decide_on) || o.sequence, "--decide-on ", ToString(o.decide_on),
            " needs sequence matching (--sequence L >= 1, unsharded)");
  VPR_CHECK(!shard.sharded() || o.decide_on == DecisionVariable::kCosine || o.decide_on == DecisionVariable::kReranked,
            "--decide-on ", ToString(o.decide_on),
            ": a sharded matcher decides on cosine or reranked (the client's merge keeps the best score, not "
            "the merged list's margin; docs/dds.md, Sharding)");
  o.threshold = std::isnan(f.threshold) ? DefaultThreshold(o.decide_on) : f.threshold;
  VPR_CHECK(std::isfinite(o.threshold), "--threshold must be a finite number");
  try {
    o.Check();
  } catch (const Error& e) {
    Fail("decision flags: ", e.what());
  }
  return o;
}

std::string DescribeDecisions(const DeciderOptions& o) {
  char text[256];
  std::snprintf(
      text, sizeof text, "%s the %d best by cosine%s, margin window %d, %s, known place when %s >= %g",
      o.single.rerank ? "re-ranking" : "deciding on", o.single.candidates,
      o.single.rerank
          ? (" (tolerance " + Trimmed(o.single.tolerance) + ", weight " + Trimmed(o.single.weight) + ")").c_str()
          : "",
      o.single.margin.window,
      o.sequence ? ("sequences of " + std::to_string(o.sequence_options.length)).c_str() : "no sequences",
      ToString(o.decide_on), o.threshold);
  return text;
}

}  // namespace vpr::matcher
